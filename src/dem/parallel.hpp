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
}  // namespace dem
