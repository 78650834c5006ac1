#pragma once
// The models file `mcbench calibrate -o models.json` writes and a rail scenario's `models`
// field reads: {"version": 1, "sensors": {"sonar1": {...}, ...}, "motion": {...}}.
// Units as in robots/rail/rail_models.h. Reading checks every field (InputError names the JSON
// pointer inside the file, prefixed with `where`).
#include <string>
#include <string_view>

#include "mcb/core/input_error.h"
#include "mcb/robots/rail/rail_models.h"

namespace mcb {

std::string RailModelsToJson(const RailModels& models);
Expected<RailModels> RailModelsFromJson(std::string_view text, const std::string& where);

}  // namespace mcb
