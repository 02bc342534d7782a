// Writes the run file (docs/run-file.md, schema version 1, root attribute kind "run"). While the run goes
// on, the file is PATH.part with status = "running"; finish() marks it "finished", closes it and renames it
// to PATH. So a file at PATH is
// always a complete, finished run: a kill, a full disk or a blow-up leaves only PATH.part (status "running",
// "interrupted" or "failed"), never a file that looks complete.
#pragma once

#include <string>
#include <vector>

#include "h5file.hpp"
#include "observe/batch_record.hpp"
#include "observe/measure.hpp"
#include "observe/snapshot.hpp"
#include "scene/scene.hpp"
#include "step/system.hpp"

namespace dem {

class RunFile {
 public:
  // Creates (truncates) PATH.part and writes the scene, container and material descriptions; removes an
  // older PATH, which this run replaces (it must not stand for this run's result while it goes on).
  RunFile(const std::string& path, const Scene& scene, int threads);

  // /samples/NNNNNN: the particles at the system's current time (plain runs' snapshots).
  void write_sample(const System& system);
  // /batches, rewritten whole after each batch (the table is small).
  void write_batches(const std::vector<BatchRecord>& rows);
  // /profile and /statistics (io/measurements.hpp).
  void write_packing_measurements(const PackingMeasurements& measurements);
  // /particles (with each particle's Love-Weber stress, observe/measure.hpp particle_stress) and /contacts
  // of the final packing; `snapshot` is the packing's snapshot (observe/snapshot.hpp take_snapshot).
  void write_final_state(const Particles& particles, const Snapshot& snapshot,
                         const std::vector<Eigen::Matrix3d>& particle_stress);
  // Marks the file finished, closes it and renames PATH.part to PATH. Nothing may be written after it.
  void finish(const System& system, double wall_time_s);
  // Marks the file "failed" with the message (a blow-up, a lost particle) and flushes it; it stays PATH.part.
  void fail(const std::string& message);
  // Marks the file "interrupted" (stopped by a signal; its checkpoint resumes it) and flushes it.
  void mark_interrupted();
  // Whether `path` is a run file whose status is "finished" (false when there is no file). Throws h5::Error when
  // it cannot be read (a damaged file), so that the caller can say so instead of taking it for unfinished.
  static bool is_finished(const std::string& path);
  // The resolved scene a run file was written with (its scene_yaml attribute). Throws h5::Error.
  static std::string stored_scene_yaml(const std::string& path);
  // Where the file is while the run goes on.
  static std::string partial_path(const std::string& path) { return path + ".part"; }

  void flush() { file_.flush(); }

 private:
  void write_header(const Scene& scene, int threads);
  std::string path_;
  h5::File file_;
  std::size_t samples_ = 0;
};

// Writes particle arrays (positions, velocities, ...) into a group.
void write_particle_arrays(h5::Group& g, const Particles& p);
// Writes the contacts of a snapshot into a group (see docs/run-file.md, /contacts).
void write_contacts(h5::Group& g, const Snapshot& snapshot);
// Reads the final packing of a run file (/particles and /contacts) as a snapshot; the container and wall
// friction come from the run's scene.
Snapshot read_snapshot(const h5::File& file, const Scene& scene);

// The root attribute `kind` says what a file of this schema is: "run" (dem run) or "profile" (dem profile
// --out). Files written before the attribute existed have none: those whose `program` is "dem profile" are
// profiles, all others runs.
inline constexpr const char* kRunFileKind = "run";
inline constexpr const char* kProfileFileKind = "profile";
std::string file_kind(const h5::Group& root);
// Throws h5::Error, naming `path`, if the file is not a run file (a profile file, or another kind).
void require_run_file(const h5::Group& root, const std::string& path);

// A finished run's scene and final packing: what `dem profile` measures. Throws h5::Error, naming the file,
// if it is not a run file of this schema version, is not finished (a failed run's message says what can
// help), or has no final packing.
struct FinishedRun {
  Scene scene;
  Snapshot snapshot;
};
FinishedRun read_finished_run(const std::string& path);

// Throws h5::Error if `out_path` (not empty) names the run file itself, by any spelling (a link, "./", an
// absolute path), or an existing file that is not a profile file of dem's (another run, a file that is not HDF5
// or cannot be read, an HDF5 file dem did not write): the profile would replace it. An existing profile file
// is replaced.
void check_profile_destination(const std::string& run_path, const std::string& out_path);

// Throws h5::Error when `dem run --out` names a directory or the scene file itself (any spelling, a link),
// which the run file would replace; called before the scene is read.
void check_run_destination(const std::string& scene_path, const std::string& out_path);

// Writes `measurements` (/profile, /statistics). With `out_path` empty, into the run file itself: on a copy
// (RUN.profile.part) renamed over the run when complete, so a failure or a kill leaves the run as it was.
// Else into a new profile file `out_path` (kind "profile", program "dem profile", source_run), written as
// OUT.part and renamed to OUT when complete, like the run file. Checks check_profile_destination first.
void write_profile_file(const std::string& run_path, const std::string& out_path,
                        const PackingMeasurements& measurements);

// Flattens a vector of Vec3 into n x 3 row-major doubles.
std::vector<double> flatten(const std::vector<Vec3>& v);

}  // namespace dem
