#pragma once
// kNaN: "no value" in records, metrics and fits (a quiet NaN; never compared, tested with
// std::isnan).
#include <limits>

namespace mcb {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace mcb
