#pragma once
// Validation and copy of a plugin's estimator definition (mcb_estimator_def), as the host's
// register_estimator does it. Rules (estimator_plugin.h): type name [a-z][a-z0-9_-]*; robot
// MCB_ROBOT_RAIL or MCB_ROBOT_PLANAR; create, step and destroy not null; parameter names
// [a-z][a-z0-9_]*, unique, not "type"; DOUBLE / INT bounds finite with min <= default <= max
// (INT: an integer default); BOOL default 0 or 1; ENUM at least one value (non-empty, unique)
// and an integer default index below their count.
//
// A bad definition gives an InputError{where = library_path, code = "bad_plugin"} whose message
// names the estimator, the parameter (by position and name), the value and the rule.
#include <string>

#include "mcb/core/input_error.h"
#include "mcb/plugin/plugin_estimator.h"
#include "mcbench/estimator_plugin.h"

namespace mcb {

Expected<PluginEstimator> CopyEstimatorDefinition(const mcb_estimator_def& def,
                                                  const std::string& library_path);

}  // namespace mcb
