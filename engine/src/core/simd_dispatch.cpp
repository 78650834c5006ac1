// CPU feature detection for the kernel variants (GCC's __builtin_cpu_supports, which also checks
// that the OS saves the AVX registers).
#include "core/simd_dispatch.h"

#include <cstdlib>
#include <string_view>

namespace mcb::simd {
namespace {

Level Detect() {
  const char* forced = std::getenv("MCBENCH_SIMD");
  if (forced != nullptr && std::string_view(forced) == "baseline") return Level::kBaseline;
#if MCB_HAVE_AVX2_VARIANTS
  if (__builtin_cpu_supports("avx2")) return Level::kAvx2;
#endif
  return Level::kBaseline;
}

}  // namespace

Level ActiveLevel() {
  static const Level level = Detect();
  return level;
}

const char* LevelName(Level level) { return level == Level::kAvx2 ? "avx2" : "baseline"; }

}  // namespace mcb::simd
