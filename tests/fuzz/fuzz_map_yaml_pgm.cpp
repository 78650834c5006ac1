// Occupancy grid (robots/planar/occupancy_grid.h): the input is map.yaml, a line "---", then
// the PGM bytes. Any bytes -> a grid or an InputError; a grid answers queries inside and out.
#include "fuzz_target.h"
#include "mcb/robots/planar/occupancy_grid_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = mcb::fuzz::AsText(data, size);
  const std::size_t cut = text.find("\n---\n");
  const std::string_view yaml = text.substr(0, cut);
  const std::string_view pgm = cut == std::string_view::npos ? std::string_view() : text.substr(cut + 5);
  auto grid = mcb::ParseOccupancyGrid(yaml, pgm, "fuzz.yaml");
  if (!grid.ok()) {
    if (grid.error().message.empty()) mcb::fuzz::Finding();
    return 0;
  }
  (void)grid->At(0.0, 0.0);
  (void)grid->At(1e300, -1e300);
  (void)grid->free_area_m2();
  mcb::Rng rng = mcb::MakeStream(1, 0, mcb::Purpose::kWorld);
  (void)grid->SampleFree(rng);  // a grid always has a free cell
  return 0;
}
