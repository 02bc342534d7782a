#include "step/contact_batch.hpp"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "step/highway_targets.hpp"  // before any Highway header

#include <hwy/targets.h>

namespace dem {
namespace {
SimdLevel detect() {
#if defined(DEM_HAVE_X86_SIMD_LEVELS)
  // Highway's detection, so that a level's lane kernels (compiled for Highway's targets) run on this CPU;
  // each target needs more than the evaluate_batch compilations do (AVX3 includes AVX2's needs).
  const std::int64_t cpu = hwy::SupportedTargets();
  if (cpu & HWY_AVX3) return SimdLevel::Avx512;
  if (cpu & HWY_AVX2) return SimdLevel::Avx2;
#endif
  return SimdLevel::Baseline;
}

SimdLevel initial_level() {
  const char* env = std::getenv("DEM_SIMD");
  if (env == nullptr || *env == '\0') return best_simd_level();
  const std::string name = env;
  for (SimdLevel level : {SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512}) {
    if (name != simd_level_name(level)) continue;
    if (level > best_simd_level())
      throw std::invalid_argument("DEM_SIMD = '" + name + "': this CPU supports at most '" +
                                  simd_level_name(best_simd_level()) + "'");
    return level;
  }
  throw std::invalid_argument("DEM_SIMD = '" + name + "': expected baseline, avx2 or avx512");
}
}  // namespace

SimdLevel best_simd_level() {
  static const SimdLevel best = detect();
  return best;
}

namespace {
// Read on first use, not at start-up, so that a bad DEM_SIMD is an exception the program reports.
SimdLevel& level_in_use() {
  static SimdLevel level = initial_level();
  return level;
}
}  // namespace

SimdLevel simd_level() { return level_in_use(); }

void set_simd_level(SimdLevel level) {
  if (level > best_simd_level())
    throw std::invalid_argument(std::string("set_simd_level: this CPU supports at most '") +
                                simd_level_name(best_simd_level()) + "', not '" + simd_level_name(level) + "'");
  level_in_use() = level;
}

const char* simd_level_name(SimdLevel level) {
  switch (level) {
    case SimdLevel::Baseline: return "baseline";
    case SimdLevel::Avx2: return "avx2";
    case SimdLevel::Avx512: return "avx512";
  }
  return "unknown";
}
}  // namespace dem
