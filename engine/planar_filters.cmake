# Planar filters: particle filter, motion and sensor models, resampling, EKF, point builder.
target_sources(mcb_planar PRIVATE
  src/spec/planar_point.cpp
)
