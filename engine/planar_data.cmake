# Planar data: readers, reference cleaning, camera offset, simulator, scenario source builder.
target_sources(mcb_planar PRIVATE
)
