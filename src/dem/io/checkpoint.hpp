// The feeding protocol's checkpoint (docs/run-file.md, "The checkpoint"): a separate HDF5 file, OUT.ckpt, with
// the whole state after the last finished batch, so that a resumed run is bitwise the uninterrupted one:
// particles, neighbour list with its contact histories, wall-contact histories, the random generator's
// state and the batch table, and the resolved scene it was made with (a resume checks it against its own).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <gsl/gsl_rng.h>

#include "h5file.hpp"
#include "observe/batch_record.hpp"
#include "step/system.hpp"

namespace dem {

// The protocol's own progress, saved beside the system and the random generator.
struct ProtocolState {
  std::int64_t batches_done = 0;
  double wall_time_s = 0;  // wall-clock time of the run so far, over all its processes
  std::vector<BatchRecord> batches;
};

std::string checkpoint_path(const std::string& out);

// Written under a temporary name and renamed into place, so a kill at any moment leaves either the previous
// or the new checkpoint, never a half-written one. `scene_yaml` is the run's resolved scene (scene_to_yaml),
// stored as the root attribute scene_yaml; the root attribute program_version is this dem's (kProgramVersion).
void write_checkpoint(const std::string& out, const std::string& scene_yaml, const System& system, const gsl_rng* rng,
                      const ProtocolState& st);

// The resolved scene the checkpoint of the run `out` was made with; empty for a checkpoint written before
// checkpoints recorded it. Throws h5::Error if the checkpoint cannot be read.
std::optional<std::string> checkpoint_scene_yaml(const std::string& out);
// The program_version of the dem that wrote the checkpoint of the run `out`; empty for a checkpoint written
// before checkpoints recorded it. Throws h5::Error if the checkpoint cannot be read.
std::optional<std::string> checkpoint_program_version(const std::string& out);
// The largest sweep block (sweep_block_particles(), step/parallel.hpp: part of the force sweep's summation order)
// the checkpoint of the run `out` was made with; empty for a checkpoint written before checkpoints recorded it.
// Throws h5::Error if the checkpoint cannot be read.
std::optional<std::int64_t> checkpoint_sweep_block_particles(const std::string& out);

// Restores the checkpoint of the run `out` into an empty `system` and into `rng`; returns the progress.
ProtocolState read_checkpoint(const std::string& out, System& system, gsl_rng* rng);

// The System's part of a checkpoint, under `root`: /particles, /neighbors (the list with the pair histories)
// and /walls (the wall-contact histories), the histories as the law declares them (law/history.hpp: one row
// per contact, its slots side by side). Reading needs an empty System of the same scene; a checkpoint whose
// histories do not fit the scene's law is refused (SimulationError). The clock is not part of it (the
// checkpoint's root attributes hold it).
void write_system_state(h5::Group& root, const System& system);
void read_system_state(const h5::Group& root, System& system);

}  // namespace dem
