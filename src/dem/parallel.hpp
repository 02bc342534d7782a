// Threading policy. Loops over particles run in parallel only when there is enough work: below the
// threshold the fork/join cost (and, on a loaded machine, waiting for a descheduled thread at every
// barrier) outweighs the gain. Results never depend on it: each iteration writes only its own slots.
// Tests that check thread-independence lower it (set_min_parallel_particles or the environment variable
// DEM_MIN_PARALLEL_PARTICLES) so that small systems really run threaded.
#pragma once

#include <cstddef>

namespace dem {
std::size_t min_parallel_particles();
void set_min_parallel_particles(std::size_t n);

// Particles per block of the force sweep (forces.cpp: a block's rows and the reverse pairs within it are
// summed by one thread). Part of the summation order: for a given value the results are bitwise the same
// with any number of threads; another value changes their last bits, not their physics. Default 2048; tests
// lower it so that small systems span several blocks (set_sweep_block_particles, >= 1, or the environment
// variable DEM_SWEEP_BLOCK_PARTICLES).
std::size_t sweep_block_particles();
void set_sweep_block_particles(std::size_t n);
}  // namespace dem
