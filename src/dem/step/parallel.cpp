#include "step/parallel.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace dem {
namespace {
std::size_t initial_threshold() {
  if (const char* env = std::getenv("DEM_MIN_PARALLEL_PARTICLES")) return std::stoul(env);
  return 4096;
}
std::size_t threshold = initial_threshold();
std::size_t initial_sweep_block() {
  if (const char* env = std::getenv("DEM_SWEEP_BLOCK_PARTICLES")) return std::max<std::size_t>(1, std::stoul(env));
  return 8192;
}
std::size_t sweep_block = initial_sweep_block();
}  // namespace

std::size_t min_parallel_particles() { return threshold; }
void set_min_parallel_particles(std::size_t n) { threshold = n; }
std::size_t sweep_block_particles() { return sweep_block; }
std::size_t sweep_block_for(std::size_t n) {
  return std::clamp<std::size_t>((n + 7) / 8, std::min<std::size_t>(256, sweep_block), sweep_block);
}
void set_sweep_block_particles(std::size_t n) {
  if (n == 0) throw std::invalid_argument("set_sweep_block_particles: a block holds at least one particle");
  sweep_block = n;
}
}  // namespace dem
