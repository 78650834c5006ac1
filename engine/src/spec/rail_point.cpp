// Placeholder until the rail robot lands: every rail scenario is rejected with a clear message.
#include "spec/point_builder.h"

namespace mcb {

Expected<TrialRunnerPtr> BuildRailPoint(const nlohmann::json&, const nlohmann::json&,
                                          const BuildContext&) {
  return InputError{"/scenario/robot", "the rail robot is not available in this build yet"};
}

}  // namespace mcb
