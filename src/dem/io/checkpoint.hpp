// The feeding protocol's checkpoint (docs/run-file.md, "Checkpoint"): a separate HDF5 file, OUT.ckpt, with
// the whole state after the last finished batch, so that a resumed run is bitwise the uninterrupted one:
// particles, neighbour list with its contact histories, wall-contact histories, the random generator's
// state and the batch table.
#pragma once

#include <cstdint>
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
// or the new checkpoint, never a half-written one.
void write_checkpoint(const std::string& out, const System& system, const gsl_rng* rng, const ProtocolState& st);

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
