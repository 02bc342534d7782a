#include "h5file.hpp"

#include <algorithm>
#include <mutex>

namespace h5 {

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = o.id_;
    closer_ = o.closer_;
    o.id_ = -1;
  }
  return *this;
}

Handle::~Handle() {
  if (id_ >= 0 && closer_) closer_(id_);
}

void silence_library_errors() {
  static std::once_flag once;
  std::call_once(once, [] {
    // No library shutdown at exit: every file is closed by its Handle, and after a failed write (a full disk)
    // HDF5's own atexit clean-up crashed closing the half-closed file, turning a clean error into a segfault.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  });
}

namespace {

Handle check(hid_t id, herr_t (*closer)(hid_t), const std::string& what) {
  if (id < 0) throw Error(what);
  return Handle(id, closer);
}

void check_status(herr_t status, const std::string& what) {
  if (status < 0) throw Error(what);
}

// What HDF5's error stack says went wrong, innermost first: e.g. "incorrect metadata checksum after all read
// attempts" for damaged metadata. Every file dem writes is in the 1.8 format (File), whose object headers, B-trees
// and fractal heaps carry checksums, so the attributes (the scene text, the material's numbers) and the file's
// structure are checked by HDF5 itself on every read (the datasets' values are not: write_dataset).
std::string library_reason() {
  std::vector<std::string> messages;  // each error's description, then its minor message, innermost first
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
    auto& m = *static_cast<std::vector<std::string>*>(out);
    if (e->desc) m.emplace_back(e->desc);
    char minor[256] = "";
    if (H5Eget_msg(e->min_num, nullptr, minor, sizeof minor) > 0) m.emplace_back(minor);
    return 0;
  }, &messages);
  for (const std::string& m : messages)
    if (m.find("checksum") != std::string::npos) return m;
  return messages.empty() ? std::string("unknown HDF5 error") : messages.front();
}

// An error for an object whose metadata HDF5 cannot read: with the library's reason, and the likely cause.
Error damaged(const std::string& what) {
  return Error("HDF5: cannot read " + what + ": " + library_reason() + " (damaged on disk?)");
}

Handle scalar_space() { return check(H5Screate(H5S_SCALAR), H5Sclose, "HDF5: cannot create dataspace"); }

Handle string_type(std::size_t size) {
  Handle t = check(H5Tcopy(H5T_C_S1), H5Tclose, "HDF5: cannot create string type");
  H5Tset_size(t.id(), std::max<std::size_t>(size, 1));
  H5Tset_strpad(t.id(), H5T_STR_NULLPAD);
  H5Tset_cset(t.id(), H5T_CSET_UTF8);
  return t;
}

template <class T>
hid_t native_type();
template <>
hid_t native_type<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t native_type<std::int64_t>() { return H5T_NATIVE_INT64; }

}  // namespace

std::string Group::where(const std::string& name) const {
  std::string p = path_ == "/" ? "/" + name : path_ + "/" + name;
  return "'" + p + "' in " + file_;
}

bool Group::has(const std::string& name) const {
  // Check each component so that a missing intermediate group is not an error.
  std::size_t start = 0;
  while (start <= name.size()) {
    std::size_t slash = name.find('/', start);
    std::string part = name.substr(0, slash == std::string::npos ? name.size() : slash);
    // Negative is an error, not "absent": a damaged file must not read as one that lacks the object.
    const htri_t exists = H5Lexists(h_.id(), part.c_str(), H5P_DEFAULT);
    if (exists < 0) throw damaged("link " + where(part));
    if (exists == 0) return false;
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return true;
}

namespace {
// Whether `obj` has attribute `name`. An error (HDF5's metadata checksum failed) throws: read as "absent" it sent
// a damaged scene attribute down the path of files written before the attribute existed ("older dem").
bool attribute_exists(hid_t obj, const std::string& name, const std::string& where) {
  const htri_t exists = H5Aexists(obj, name.c_str());
  if (exists < 0) throw damaged("attribute '" + name + "' on " + where);
  return exists > 0;
}
}  // namespace

bool Group::has_attribute(const std::string& name) const {
  return attribute_exists(h_.id(), name, "'" + path_ + "' in " + file_);
}

Group Group::create_group(const std::string& name) {
  Handle g = check(H5Gcreate2(h_.id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                   "HDF5: cannot create group " + where(name));
  return Group(std::move(g), file_, path_ == "/" ? "/" + name : path_ + "/" + name);
}

Group Group::open_group(const std::string& name) const {
  if (!has(name)) throw Error("HDF5: missing group " + where(name));
  const hid_t id = H5Gopen2(h_.id(), name.c_str(), H5P_DEFAULT);
  if (id < 0) throw damaged("group " + where(name));
  Handle g(id, H5Gclose);
  return Group(std::move(g), file_, path_ == "/" ? "/" + name : path_ + "/" + name);
}

Group Group::require_group(const std::string& name) { return has(name) ? open_group(name) : create_group(name); }

void Group::remove(const std::string& name) {
  if (has(name)) check_status(H5Ldelete(h_.id(), name.c_str(), H5P_DEFAULT), "HDF5: cannot remove " + where(name));
}

namespace {
void write_attribute_raw(hid_t obj, const std::string& name, hid_t type, const void* data, const std::string& where) {
  if (attribute_exists(obj, name, where)) H5Adelete(obj, name.c_str());
  Handle space = scalar_space();
  Handle a = check(H5Acreate2(obj, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                   "HDF5: cannot create attribute '" + name + "' on " + where);
  check_status(H5Awrite(a.id(), type, data), "HDF5: cannot write attribute '" + name + "' on " + where);
}

std::string read_string_attribute(hid_t obj, const std::string& name, const std::string& where) {
  if (!attribute_exists(obj, name, where)) throw Error("HDF5: missing attribute '" + name + "' on " + where);
  const hid_t id = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
  if (id < 0) throw damaged("attribute '" + name + "' on " + where);
  Handle a(id, H5Aclose);
  Handle t = check(H5Aget_type(a.id()), H5Tclose, "HDF5: attribute type");
  if (H5Tget_class(t.id()) != H5T_STRING) throw Error("HDF5: attribute '" + name + "' on " + where + " is not a string");
  if (H5Tis_variable_str(t.id()) > 0) {
    char* buf = nullptr;
    Handle mt = check(H5Tcopy(H5T_C_S1), H5Tclose, "HDF5: type");
    H5Tset_size(mt.id(), H5T_VARIABLE);
    H5Tset_cset(mt.id(), H5Tget_cset(t.id()));  // ASCII and UTF-8 strings do not convert into each other
    check_status(H5Aread(a.id(), mt.id(), &buf), "HDF5: cannot read attribute '" + name + "'");
    std::string s = buf ? buf : "";
    H5free_memory(buf);
    return s;
  }
  std::size_t size = H5Tget_size(t.id());
  std::string s(size, '\0');
  check_status(H5Aread(a.id(), t.id(), s.data()), "HDF5: cannot read attribute '" + name + "'");
  s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
  return s;
}
}  // namespace

void Group::set_attribute(const std::string& name, double value) {
  write_attribute_raw(h_.id(), name, H5T_NATIVE_DOUBLE, &value, "'" + path_ + "' in " + file_);
}
void Group::set_attribute(const std::string& name, std::int64_t value) {
  write_attribute_raw(h_.id(), name, H5T_NATIVE_INT64, &value, "'" + path_ + "' in " + file_);
}
void Group::set_attribute(const std::string& name, const std::string& value) {
  Handle t = string_type(value.size());
  write_attribute_raw(h_.id(), name, t.id(), value.data(), "'" + path_ + "' in " + file_);
}

double Group::attribute_double(const std::string& name) const {
  if (!has_attribute(name)) throw Error("HDF5: missing attribute '" + name + "' on '" + path_ + "' in " + file_);
  const hid_t id = H5Aopen(h_.id(), name.c_str(), H5P_DEFAULT);
  if (id < 0) throw damaged("attribute '" + name + "' on '" + path_ + "' in " + file_);
  Handle a(id, H5Aclose);
  double v = 0;
  check_status(H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v), "HDF5: attribute '" + name + "' on '" + path_ + "' is not a number");
  return v;
}
std::int64_t Group::attribute_int(const std::string& name) const {
  if (!has_attribute(name)) throw Error("HDF5: missing attribute '" + name + "' on '" + path_ + "' in " + file_);
  const hid_t id = H5Aopen(h_.id(), name.c_str(), H5P_DEFAULT);
  if (id < 0) throw damaged("attribute '" + name + "' on '" + path_ + "' in " + file_);
  Handle a(id, H5Aclose);
  std::int64_t v = 0;
  check_status(H5Aread(a.id(), H5T_NATIVE_INT64, &v), "HDF5: attribute '" + name + "' on '" + path_ + "' is not an integer");
  return v;
}
std::string Group::attribute_string(const std::string& name) const {
  return read_string_attribute(h_.id(), name, "'" + path_ + "' in " + file_);
}

namespace {
template <class T>
void write_dataset(Group& g, hid_t gid, const std::string& name, const T* data, std::size_t rows, std::size_t cols,
                   int rank, const std::string& where) {
  g.remove(name);
  hsize_t dims[2] = {rows, cols};
  Handle space = check(H5Screate_simple(rank, dims, nullptr), H5Sclose, "HDF5: dataspace for " + where);
  Handle dcpl = check(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "HDF5: property list");
  const hsize_t values = rows * (rank == 2 ? cols : 1);
  if (values > 0) {
    // Every non-empty dataset is chunked so that it can carry HDF5's Fletcher-32 checksum (a filter needs a
    // chunked layout): a checkpoint or run file whose stored data was damaged on disk is then refused when it
    // is read ("cannot read ..."), instead of being resumed or fitted with wrong numbers. HDF5 checks the sum
    // on every read by default (H5Pset_edc_check). Large arrays are also compressed: particle snapshots
    // dominate the file size. The checksum is taken last, over the stored (compressed) bytes.
    hsize_t chunk[2] = {std::min<hsize_t>(rows, 65536), rank == 2 ? cols : 1};
    check_status(H5Pset_chunk(dcpl.id(), rank, chunk), "HDF5: chunk layout for " + where);
    if (values >= 4096) check_status(H5Pset_deflate(dcpl.id(), 1), "HDF5: compression for " + where);
    check_status(H5Pset_fletcher32(dcpl.id()), "HDF5: checksum for " + where);
  }
  Handle d = check(H5Dcreate2(gid, name.c_str(), native_type<T>(), space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
                   H5Dclose, "HDF5: cannot create dataset " + where);
  if (rows > 0) check_status(H5Dwrite(d.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "HDF5: cannot write " + where);
}

template <class T>
std::vector<T> read_dataset(hid_t gid, const std::string& name, const std::string& where) {
  const htri_t exists = H5Lexists(gid, name.c_str(), H5P_DEFAULT);
  if (exists < 0) throw damaged("dataset " + where);
  if (exists == 0) throw Error("HDF5: missing dataset " + where);
  const hid_t id = H5Dopen2(gid, name.c_str(), H5P_DEFAULT);
  if (id < 0) throw damaged("dataset " + where);
  Handle d(id, H5Dclose);
  Handle space = check(H5Dget_space(d.id()), H5Sclose, "HDF5: dataspace of " + where);
  hssize_t n = H5Sget_simple_extent_npoints(space.id());
  if (n < 0) throw Error("HDF5: bad extent of " + where);
  std::vector<T> out(static_cast<std::size_t>(n));
  if (n > 0) check_status(H5Dread(d.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "HDF5: cannot read " + where +
                                " (damaged on disk? a checksum or the decompression failed)");
  return out;
}
}  // namespace

void Group::write(const std::string& name, const std::vector<double>& data) {
  write_dataset(*this, h_.id(), name, data.data(), data.size(), 1, 1, where(name));
}
void Group::write(const std::string& name, const std::vector<std::int64_t>& data) {
  write_dataset(*this, h_.id(), name, data.data(), data.size(), 1, 1, where(name));
}
void Group::write(const std::string& name, const std::vector<double>& flat, std::size_t rows, std::size_t cols) {
  if (flat.size() != rows * cols) throw Error("HDF5: size mismatch writing " + where(name));
  write_dataset(*this, h_.id(), name, flat.data(), rows, cols, 2, where(name));
}
void Group::write(const std::string& name, const std::vector<std::int64_t>& flat, std::size_t rows, std::size_t cols) {
  if (flat.size() != rows * cols) throw Error("HDF5: size mismatch writing " + where(name));
  write_dataset(*this, h_.id(), name, flat.data(), rows, cols, 2, where(name));
}
std::vector<double> Group::read_doubles(const std::string& name) const { return read_dataset<double>(h_.id(), name, where(name)); }
std::vector<std::int64_t> Group::read_ints(const std::string& name) const {
  return read_dataset<std::int64_t>(h_.id(), name, where(name));
}

std::vector<std::size_t> Group::shape(const std::string& name) const {
  if (!has(name)) throw Error("HDF5: missing dataset " + where(name));
  const hid_t id = H5Dopen2(h_.id(), name.c_str(), H5P_DEFAULT);
  if (id < 0) throw damaged("dataset " + where(name));
  Handle d(id, H5Dclose);
  Handle space = check(H5Dget_space(d.id()), H5Sclose, "HDF5: dataspace");
  int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0) throw Error("HDF5: bad rank of " + where(name));
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  return std::vector<std::size_t>(dims.begin(), dims.end());
}

void Group::set_dataset_attribute(const std::string& dataset, const std::string& name, const std::string& value) {
  Handle d = check(H5Dopen2(h_.id(), dataset.c_str(), H5P_DEFAULT), H5Dclose, "HDF5: cannot open dataset " + where(dataset));
  Handle t = string_type(value.size());
  write_attribute_raw(d.id(), name, t.id(), value.data(), where(dataset));
}

std::string Group::dataset_attribute_string(const std::string& dataset, const std::string& name) const {
  Handle d = check(H5Dopen2(h_.id(), dataset.c_str(), H5P_DEFAULT), H5Dclose, "HDF5: cannot open dataset " + where(dataset));
  return read_string_attribute(d.id(), name, where(dataset));
}

std::vector<std::string> Group::children() const {
  std::vector<std::string> names;
  auto cb = [](hid_t, const char* name, const H5L_info_t*, void* op) -> herr_t {
    static_cast<std::vector<std::string>*>(op)->emplace_back(name);
    return 0;
  };
  if (H5Literate(h_.id(), H5_INDEX_NAME, H5_ITER_INC, nullptr, cb, &names) < 0)
    throw damaged("the members of '" + path_ + "' in " + file_);
  std::sort(names.begin(), names.end());
  return names;
}

File::File(const std::string& path, Mode mode) : path_(path) {
  silence_library_errors();
  hid_t id = -1;
  if (mode == Mode::Truncate) {
    // Dense attribute storage on the root group: compact attributes stop at 64 KiB, and a run's resolved
    // scene (a root attribute) can be longer when it lists particles.
    Handle fcpl = check(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "HDF5: property list");
    H5Pset_attr_phase_change(fcpl.id(), 0, 0);
    Handle fapl = check(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "HDF5: property list");
    // The 1.8 file format, not 1.10's: a 1.10 file (superblock 3) killed while open for writing is marked so
    // and cannot be opened again without `h5clear -s`, and an unfinished RUN.h5.part must stay readable for
    // diagnosis (tests/protocol: KillAndResume). The price: 1.10's single-chunk index would store the small
    // chunked datasets (chunked for their checksum, write_dataset) at no cost, where 1.8's B-tree index takes
    // about 2 kB each (a quick-profile run file of 89 datasets: 1.19 MB against 1.00 MB in 1.10 and 1.03 MB
    // without the small datasets' checksums; bench/h5_checksum_cost.py, bench/BENCHMARKS.md).
    H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id(), fapl.id());
    if (id < 0) throw Error("HDF5: cannot create file " + path + " (is the directory writable?)");
  } else {
    if (H5Fis_hdf5(path.c_str()) <= 0)
      throw Error("HDF5: cannot open " + path + ": missing, unreadable or not an HDF5 file");
    id = H5Fopen(path.c_str(), mode == Mode::Read ? H5F_ACC_RDONLY : H5F_ACC_RDWR, H5P_DEFAULT);
    if (id < 0) throw Error("HDF5: cannot open " + path + ": " + library_reason() + " (corrupt or truncated?)");
  }
  h_ = Handle(id, H5Fclose);
}

std::size_t File::verify_datasets() const {
  std::vector<std::string> names;  // every dataset, by its path from the root
  auto collect = [](hid_t, const char* name, const H5O_info_t* info, void* out) -> herr_t {
    if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  if (H5Ovisit2(h_.id(), H5_INDEX_NAME, H5_ITER_INC, collect, &names, H5O_INFO_BASIC) < 0)
    throw damaged("the objects of " + path_);
  std::vector<unsigned char> buffer;
  for (const std::string& name : names) {
    const std::string what = "dataset '/" + name + "' in " + path_;
    const hid_t id = H5Dopen2(h_.id(), name.c_str(), H5P_DEFAULT);
    if (id < 0) throw damaged(what);
    Handle d(id, H5Dclose);
    Handle file_type = check(H5Dget_type(d.id()), H5Tclose, "HDF5: the type of " + what);
    Handle type = check(H5Tget_native_type(file_type.id(), H5T_DIR_DEFAULT), H5Tclose, "HDF5: the type of " + what);
    Handle space = check(H5Dget_space(d.id()), H5Sclose, "HDF5: the dataspace of " + what);
    const hssize_t n = H5Sget_simple_extent_npoints(space.id());
    if (n < 0) throw damaged(what);
    if (n == 0) continue;  // stored without chunks or checksum: nothing on disk to check (write_dataset)
    buffer.resize(static_cast<std::size_t>(n) * H5Tget_size(type.id()));
    if (H5Dread(d.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0) throw damaged(what);
    // Variable-length values (dem writes none as datasets) were allocated by the read.
    if (H5Tdetect_class(type.id(), H5T_VLEN) > 0 || H5Tis_variable_str(type.id()) > 0)
      H5Dvlen_reclaim(type.id(), space.id(), H5P_DEFAULT, buffer.data());
  }
  return names.size();
}

Group File::root() { return static_cast<const File&>(*this).root(); }
Group File::root() const {
  const hid_t id = H5Gopen2(h_.id(), "/", H5P_DEFAULT);
  if (id < 0) throw damaged("the root group of " + path_);
  return Group(Handle(id, H5Gclose), path_, "/");
}

void File::flush() {
  if (H5Fflush(h_.id(), H5F_SCOPE_GLOBAL) < 0)
    throw Error("HDF5: cannot write " + path_ + " (disk full, quota exceeded or file-size limit?)");
}

void File::close() {
  flush();
  if (H5Fclose(h_.release()) < 0)
    throw Error("HDF5: cannot close " + path_ + " (disk full, quota exceeded or file-size limit?)");
}

}  // namespace h5
