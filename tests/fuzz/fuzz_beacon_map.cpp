// Beacon map CSV (robots/planar/beacon_map_reader.h): any bytes -> a map or an InputError.
#include "fuzz_target.h"
#include "mcb/robots/planar/beacon_map_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto map = mcb::ParseBeaconMapText(mcb::fuzz::AsText(data, size), "fuzz.csv");
  if (!map.ok() && map.error().message.empty()) mcb::fuzz::Finding();
  return 0;
}
