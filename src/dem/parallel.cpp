#include "parallel.hpp"

#include <cstdlib>
#include <string>

namespace dem {
namespace {
std::size_t initial_threshold() {
  if (const char* env = std::getenv("DEM_MIN_PARALLEL_PARTICLES")) return std::stoul(env);
  return 4096;
}
std::size_t threshold = initial_threshold();
}  // namespace

std::size_t min_parallel_particles() { return threshold; }
void set_min_parallel_particles(std::size_t n) { threshold = n; }
}  // namespace dem
