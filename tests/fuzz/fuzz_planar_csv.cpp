// Planar log CSV (robots/planar/planar_log_reader.h): any bytes -> a run or an InputError.
#include "fuzz_target.h"
#include "mcb/robots/planar/planar_log_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto run = mcb::ParsePlanarLogText(mcb::fuzz::AsText(data, size), "fuzz.csv");
  if (!run.ok() && run.error().message.empty()) mcb::fuzz::Finding();
  return 0;
}
