// Threading policy. Loops over particles run in parallel only when there is enough work: below the
// threshold the fork/join cost (and, on a loaded machine, waiting for a descheduled thread at every
// barrier) outweighs the gain. Results never depend on it: each iteration writes only its own slots.
// Tests that check thread-independence lower it (set_min_parallel_particles or the environment variable
// DEM_MIN_PARALLEL_PARTICLES) so that small systems really run threaded. The environment variables here are
// read on first use; a value that is not a whole number in range throws std::invalid_argument naming it.
#pragma once

#include <cstddef>

namespace dem {
std::size_t min_parallel_particles();
void set_min_parallel_particles(std::size_t n);

// Blocks of the force sweep (step/forces.cpp: a block's rows and the reverse pairs within it are summed by one
// thread). sweep_block_particles() is the largest block, 8192 by default; a system of n particles is swept
// in blocks of sweep_block_for(n) = n/8 rounded up, at least 256 and at most the largest, so that a small
// system still has 8 blocks to share between the threads. Part of the summation order: it depends on n,
// never on the thread count, so the results are bitwise the same with any number of threads; another
// largest block changes their last bits, not their physics. Tests lower it so that small systems span
// several blocks (set_sweep_block_particles, >= 1, or the environment variable DEM_SWEEP_BLOCK_PARTICLES).
std::size_t sweep_block_particles();
std::size_t sweep_block_for(std::size_t n);
void set_sweep_block_particles(std::size_t n);
}  // namespace dem
