#pragma once
// The plots of a gate comparison (gate/gate.h), for GET /v1/compare and `mcbench gate --html`:
//  - `paired`: every accuracy row (metric at a matched point) as the relative change
//    current / baseline - 1 in percent with the 95% CI of the change scaled the same way, a
//    rule at zero, colour by verdict; marks: one point per row with both means finite;
#include <vector>

#include "mcb/gate/gate.h"
#include "mcb/report/plot.h"

namespace mcb::report {

std::vector<Plot> ComparePlots(const gate::GateReport& report);

}  // namespace mcb::report
