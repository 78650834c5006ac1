// Rail log CSV (robots/rail/rail_log.h): any bytes -> a log or an InputError naming file:line.
#include "fuzz_target.h"
#include "mcb/robots/rail/rail_log.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto log = mcb::ParseRailLog(mcb::fuzz::AsText(data, size), "fuzz.csv");
  if (!log.ok() && log.error().message.empty()) mcb::fuzz::Finding();
  if (log.ok() && log->size() > 2) (void)mcb::SliceRailLog(*log, 1, log->size());
  return 0;
}
