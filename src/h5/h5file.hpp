// Thin RAII wrapper over the HDF5 C API, shared by the engine (writer) and the fitter (reader).
// It knows nothing about DEM: files, groups, attributes and 1-D/2-D datasets of doubles and integers.
// Every failure throws h5::Error naming the file and the object, so callers can report it and exit.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <hdf5.h>

namespace h5 {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Owns one hid_t and closes it with the matching H5*close function.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*closer)(hid_t)) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle();
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Gives up ownership: the caller closes the id (File::close, which must see the close's error).
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }

 private:
  hid_t id_ = -1;
  herr_t (*closer_)(hid_t) = nullptr;
};

// A group (the file's root is a group too). Paths are relative to this group, '/'-separated.
class Group {
 public:
  Group(Handle h, std::string file, std::string path)
      : h_(std::move(h)), file_(std::move(file)), path_(std::move(path)) {}
  Group(Group&&) = default;

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }

  bool has(const std::string& name) const;           // link exists (group or dataset)
  bool has_attribute(const std::string& name) const;
  Group create_group(const std::string& name);       // fails if it exists
  Group open_group(const std::string& name) const;   // fails if missing
  Group require_group(const std::string& name);      // open or create
  void remove(const std::string& name);              // unlink a child if present

  // Attributes on this group (scalars and strings); set_* overwrites.
  void set_attribute(const std::string& name, double value);
  void set_attribute(const std::string& name, std::int64_t value);
  void set_attribute(const std::string& name, const std::string& value);
  void set_attribute(const std::string& name, const char* value) { set_attribute(name, std::string(value)); }
  double attribute_double(const std::string& name) const;
  std::int64_t attribute_int(const std::string& name) const;
  std::string attribute_string(const std::string& name) const;

  // Datasets: 1-D vectors, or row-major 2-D arrays (rows x cols) stored flat. write_* overwrites.
  void write(const std::string& name, const std::vector<double>& data);
  void write(const std::string& name, const std::vector<std::int64_t>& data);
  void write(const std::string& name, const std::vector<double>& flat, std::size_t rows, std::size_t cols);
  void write(const std::string& name, const std::vector<std::int64_t>& flat, std::size_t rows, std::size_t cols);
  std::vector<double> read_doubles(const std::string& name) const;
  std::vector<std::int64_t> read_ints(const std::string& name) const;
  // Shape of a dataset: {n} or {rows, cols}.
  std::vector<std::size_t> shape(const std::string& name) const;
  // Dataset attributes (units are stored as a "unit" string attribute on each dataset).
  void set_dataset_attribute(const std::string& dataset, const std::string& name, const std::string& value);
  std::string dataset_attribute_string(const std::string& dataset, const std::string& name) const;

  std::vector<std::string> children() const;  // names of direct children, sorted

  hid_t id() const { return h_.id(); }

 private:
  std::string where(const std::string& name) const;
  Handle h_;
  std::string file_;
  std::string path_;
};

enum class Mode { Read, ReadWrite, Truncate };

class File {
 public:
  // Opens (Read, ReadWrite) or creates (Truncate) a file. Throws Error with the path if that fails,
  // including for a file that exists but is not HDF5.
  File(const std::string& path, Mode mode);
  Group root();
  Group root() const;
  const std::string& path() const { return path_; }
  void flush();
  // Reads every dataset of the file in full through HDF5's filters, so that the Fletcher-32 checksum of each
  // stored chunk (write_dataset) and the decompression are checked: reading only the attributes (the status, the
  // scene) checks the file's metadata, never the datasets' values. Throws Error naming the first dataset that
  // fails, the file and HDF5's reason; returns how many datasets were read. Costs about a full read of the file.
  std::size_t verify_datasets() const;
  // Flushes and closes the file now (instead of at destruction), throwing Error if that fails: a file is
  // renamed into place only once it is completely on disk. Any later use of this File is an error.
  void close();

 private:
  Handle h_;
  std::string path_;
};

// Turns off HDF5's own error printing (we report errors ourselves). Called once by File.
void silence_library_errors();

}  // namespace h5
