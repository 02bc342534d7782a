// What a reader of run files says when it is given a feeding run's checkpoint instead: one wording for dem's reader
// (src/dem/io/run_file.cpp, read_finished_run: dem profile) and janssen-fit's (src/fit/run_file.cpp, check_root), which
// both link janssen_h5 and neither the other (the two had each spelled the same sentence).
//
// The checkpoint (docs/run-file.md, "The checkpoint") is RUN.h5.ckpt beside the run RUN.h5 that `dem run --out RUN.h5`
// writes; its root has `batches_done` and no `schema_version`. Without a word for it, the readers said "missing
// attribute 'schema_version'" or "run-file schema_version -1", which named neither the file's kind nor what to do.
#pragma once

#include <cstdint>
#include <string>

#include "h5file.hpp"

namespace h5 {

// The suffix dem gives a run's checkpoint (src/dem/io/checkpoint.cpp, checkpoint_path: OUT + ".ckpt").
inline constexpr const char* checkpoint_suffix = ".ckpt";

// Whether `root` is a feeding run's checkpoint rather than a run file.
inline bool is_feeding_checkpoint(const Group& root) {
  return !root.has_attribute("schema_version") && root.has_attribute("batches_done");
}

// "PATH: is the checkpoint of an unfinished feeding run (after batch N), not a run file: finish the run with
// dem run SCENE --out RUN --resume, then give RUN", with RUN the run's own path where PATH is RUN + ".ckpt"
// (what dem writes) and the placeholder RUN.h5 otherwise (a renamed checkpoint).
inline std::string checkpoint_given_as_run_file(const std::string& path, std::int64_t batches_done) {
  const std::string suffix = checkpoint_suffix;
  const bool named_by_dem = path.size() > suffix.size() && path.ends_with(suffix);
  const std::string run = named_by_dem ? path.substr(0, path.size() - suffix.size()) : "RUN.h5";
  return path + ": is the checkpoint of an unfinished feeding run (after batch " + std::to_string(batches_done) +
         "), not a run file: finish the run with dem run SCENE --out " + run + " --resume, then give " + run;
}

}  // namespace h5
