// The feeding protocol (the paper's experiment): insert a batch above the pile without overlaps
// (insertion.hpp), let it settle by the scene's criterion (settling.hpp), record the batch (bottom stress,
// fill height, ...; observe/batch_record.hpp), checkpoint (io/checkpoint.hpp), repeat; then measure the final
// packing (observe/measure.hpp). See docs/scene.md (feeding), docs/run-file.md (/batches) and
// docs/run-file.md, "The checkpoint".
#pragma once

#include <string>

#include "protocol/feeding_observer.hpp"
#include "scene/scene.hpp"

namespace dem {

// What run_feeding does with an earlier attempt at out_path (docs/run-file.md, "The checkpoint").
enum class ResumeMode {
  Start,            // from the beginning (an older file at out_path is replaced)
  Resume,           // from the checkpoint out_path.ckpt (the batches after the last finished one); a checkpoint
                    // or a finished run made with another scene is refused (SceneError, naming the first key)
  ResumeOrRestart,  // as Resume, but such a checkpoint or finished run is removed, with a line on stderr, and the
                    // run starts from the beginning
};

// Runs a feeding scene to the end, writing `out_path`, from the beginning or (`resume`) from the checkpoint
// out_path.ckpt. Returns the process exit code: 0, or 128 + the
// signal when SIGTERM or SIGINT stopped it (the checkpoint is kept). `observer` (optional; bench/fill_profile)
// is told each phase of the run and each settling check; it changes nothing in what is written.
int run_feeding(const Scene& scene, const std::string& out_path, int threads, bool quiet, ResumeMode resume,
                FeedingObserver* observer = nullptr);

}  // namespace dem
