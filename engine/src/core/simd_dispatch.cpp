// CPU feature detection for the kernel variants (GCC's __builtin_cpu_supports, which also checks
// that the OS saves the AVX registers).
#include "core/simd_dispatch.h"

#include <cstdlib>
#include <string_view>

namespace mcb::simd {
namespace {

Level Detect() {
  const char* forced = std::getenv("MCBENCH_SIMD");
  const std::string_view cap = forced == nullptr ? "" : forced;
  if (cap == "baseline") return Level::kBaseline;
#if MCB_HAVE_AVX2_VARIANTS
  if (cap != "avx2" && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw"))
    return Level::kAvx512;
  if (__builtin_cpu_supports("avx2")) return Level::kAvx2;
#endif
  return Level::kBaseline;
}

}  // namespace

Level ActiveLevel() {
  static const Level level = Detect();
  return level;
}

const char* LevelName(Level level) {
  switch (level) {
    case Level::kAvx512:
      return "avx512";
    case Level::kAvx2:
      return "avx2";
    case Level::kBaseline:
      break;
  }
  return "baseline";
}

}  // namespace mcb::simd
