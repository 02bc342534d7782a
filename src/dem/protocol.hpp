// The feeding protocol (the paper's experiment): insert a batch above the pile without overlaps, let it
// settle by the scene's criterion, record the batch (bottom stress, fill height, ...), checkpoint, repeat;
// then measure the final packing. See docs/scene.md (feeding) and docs/run-file.md (/batches, /checkpoint).
#pragma once

#include <string>

#include "scene.hpp"

namespace dem {

// Runs a feeding scene to the end, writing `out_path`. With `resume`, continues from the last checkpoint
// in an existing run file. Returns the process exit code (0).
int run_feeding(const Scene& scene, const std::string& out_path, int threads, bool quiet, bool resume);

}  // namespace dem
