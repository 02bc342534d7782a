#include "step/parallel.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace dem {
namespace {
// A count from the environment variable `name` (unset or empty: `fallback`). Read on first use, not at
// start-up, so that a bad value is an exception the program reports (as DEM_SIMD's, step/contact_batch.cpp),
// naming the variable, the value and what was expected: all of it a whole number, none of "12abc" or "-5".
std::size_t count_from_environment(const char* name, std::size_t fallback, std::size_t min) {
  const char* env = std::getenv(name);
  if (env == nullptr || *env == '\0') return fallback;
  const std::string text = env;
  std::size_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < min)
    throw std::invalid_argument(std::string(name) + " = '" + text + "': expected a whole number >= " +
                                std::to_string(min));
  return value;
}
std::size_t& threshold() {
  static std::size_t value = count_from_environment("DEM_MIN_PARALLEL_PARTICLES", 4096, 0);
  return value;
}
std::size_t& sweep_block() {
  static std::size_t value = count_from_environment("DEM_SWEEP_BLOCK_PARTICLES", 8192, 1);
  return value;
}
}  // namespace

std::size_t min_parallel_particles() { return threshold(); }
void set_min_parallel_particles(std::size_t n) { threshold() = n; }
std::size_t sweep_block_particles() { return sweep_block(); }
std::size_t sweep_block_for(std::size_t n) {
  const std::size_t largest = sweep_block();
  return std::clamp<std::size_t>((n + 7) / 8, std::min<std::size_t>(256, largest), largest);
}
void set_sweep_block_particles(std::size_t n) {
  if (n == 0) throw std::invalid_argument("set_sweep_block_particles: a block holds at least one particle");
  sweep_block() = n;
}
}  // namespace dem
