// Writes the run file (docs/run-file.md, schema version 1). The file says status = "running" from its
// creation until finish(); a reader must take only "finished" files as results.
#pragma once

#include <string>

#include "h5file.hpp"
#include "scene.hpp"
#include "snapshot.hpp"
#include "system.hpp"

namespace dem {

class RunFile {
 public:
  // Creates (truncates) the file and writes the scene, container and material descriptions.
  RunFile(const std::string& path, const Scene& scene, int threads);
  // Reopens an existing run file to continue it (resume).
  RunFile(const std::string& path, const Scene& scene, int threads, bool reopen);

  void write_sample(const System& system);
  void write_final_state(const System& system);  // /particles and /contacts
  void finish(const System& system, double wall_time_s);
  void fail(const std::string& message);

  h5::Group root() { return file_.root(); }
  h5::File& file() { return file_; }
  void flush() { file_.flush(); }

 private:
  void write_header(const Scene& scene, int threads);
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

// Flattens a vector of Vec3 into n x 3 row-major doubles.
std::vector<double> flatten(const std::vector<Vec3>& v);

}  // namespace dem
