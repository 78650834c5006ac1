#pragma once
// The lab grid's alignment (grid_alignment.h) computed once per input: kept in the on-disk cache
// (core/disk_cache.h, kind "grid-alignment") under a key that is the SHA-256 of everything the
// alignment reads (the grid's size, resolution, origin, placement and cells; the run's valid
// reference positions; the options) and the alignment's version, so a changed map or run, or a
// changed reader, is a new entry. The stored alignment is exact (hexadecimal floating point), so
// a cache hit gives the same bits as computing it. A corrupt or stale entry is recomputed and
// stored again.
#include <optional>
#include <string>
#include <string_view>

#include "mcb/core/disk_cache.h"
#include "mcb/robots/planar/grid_alignment.h"

namespace mcb {

// Bump when AlignGridToPath gives other numbers for the same input.
inline constexpr int kGridAlignmentVersion = 1;

std::string GridAlignmentKey(const OccupancyGrid& grid, const PlanarRun& run,
                             const GridAlignmentOptions& options = {});

std::string EncodeGridAlignment(const GridAlignment& alignment);
// Nothing when `text` is not a whole encoded alignment.
std::optional<GridAlignment> DecodeGridAlignment(std::string_view text);

// AlignGridToPath through `cache` (an off cache computes every time).
GridAlignment CachedAlignGridToPath(const OccupancyGrid& grid, const PlanarRun& run,
                                    const DiskCache& cache,
                                    const GridAlignmentOptions& options = {});

}  // namespace mcb
