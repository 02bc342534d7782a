// The feeding protocol (the paper's experiment): insert a batch above the pile without overlaps, let it
// settle by the scene's criterion, record the batch (bottom stress, fill height, ...), checkpoint, repeat;
// then measure the final packing. See docs/scene.md (feeding) and docs/run-file.md (/batches, /checkpoint).
#pragma once

#include <cstddef>
#include <string>

#include <gsl/gsl_rng.h>

#include "h5file.hpp"

#include "scene.hpp"
#include "system.hpp"

namespace dem {

// Inserts one batch of `count` spheres (diameters and positions drawn from `rng`) without overlaps in a
// region above the pile (see protocol.cpp) and adds them to `system` in spatial order: layers of one
// largest diameter from the bottom of the region, then rows in y, then x. Deterministic for a given rng state.
void insert_batch(System& system, const Scene& scene, gsl_rng* rng, std::size_t count);

// Runs a feeding scene to the end, writing `out_path`. With `resume`, continues from the last checkpoint
// in an existing run file. Returns the process exit code (0).
int run_feeding(const Scene& scene, const std::string& out_path, int threads, bool quiet, bool resume);

// The System's part of a checkpoint (docs/run-file.md, /checkpoint): particles, the neighbour list and the
// contact histories, as the law declares them (law/history.hpp). Reading needs an empty System of the same
// scene; a checkpoint whose histories do not fit the scene's law is refused (SimulationError), and the
// clock is not part of it.
void write_system_state(h5::Group& root, const System& system);
void read_system_state(const h5::Group& root, System& system);

}  // namespace dem
