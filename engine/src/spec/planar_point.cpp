// Placeholder until the planar robot lands: every planar scenario is rejected with a clear message.
#include "spec/point_builder.h"

namespace mcb {

Expected<TrialRunnerPtr> BuildPlanarPoint(const nlohmann::json&, const nlohmann::json&,
                                          const BuildContext&) {
  return InputError{"/scenario/robot", "the planar robot is not available in this build yet"};
}

}  // namespace mcb
