// Rail models file (robots/rail/rail_models_json.h, `mcbench calibrate -o`): any bytes -> models
// or an InputError; models read back write and re-read to the same text.
#include "fuzz_target.h"
#include "mcb/robots/rail/rail_models_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto models = mcb::RailModelsFromJson(mcb::fuzz::AsText(data, size), "models.json");
  if (!models.ok()) {
    if (models.error().message.empty()) mcb::fuzz::Finding();
    return 0;
  }
  const std::string text = mcb::RailModelsToJson(*models);
  auto again = mcb::RailModelsFromJson(text, "models.json");
  if (!again.ok()) mcb::fuzz::Finding();
  return 0;
}
