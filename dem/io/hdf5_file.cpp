#include "io/hdf5_file.h"

#include <hdf5.h>

#include <fmt/core.h>

namespace rockdem {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw Hdf5Error(fmt::format("HDF5 file '{}': {}", path, what));
}

// Silences HDF5's own error stack printing while alive; errors are reported by our exceptions instead.
struct QuietErrors {
  H5E_auto2_t func = nullptr;
  void* data = nullptr;
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func, data); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
};

struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Handle() {
    if (id >= 0) close(id);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
};

template <class T>
hid_t native_type();
template <>
hid_t native_type<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t native_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <>
hid_t native_type<std::uint32_t>() { return H5T_NATIVE_UINT32; }

template <class T>
void write_dataset(hid_t file, const std::string& path, const std::string& name, const std::vector<T>& data,
                   std::size_t cols) {
  QuietErrors quiet;
  if (cols == 0 || data.size() % cols != 0) fail(path, fmt::format("dataset '{}': size {} is not a multiple of {}", name, data.size(), cols));
  const hsize_t dims[2] = {static_cast<hsize_t>(data.size() / cols), static_cast<hsize_t>(cols)};
  Handle space(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.id, 1);
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0) H5Ldelete(file, name.c_str(), H5P_DEFAULT);
  Handle ds(H5Dcreate2(file, name.c_str(), native_type<T>(), space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (ds.id < 0) fail(path, fmt::format("cannot create dataset '{}'", name));
  if (!data.empty() && H5Dwrite(ds.id, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail(path, fmt::format("cannot write dataset '{}'", name));
}

template <class T>
std::vector<T> read_dataset(hid_t file, const std::string& path, const std::string& name, std::size_t* cols) {
  QuietErrors quiet;
  Handle ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (ds.id < 0) fail(path, fmt::format("no dataset '{}'", name));
  Handle space(H5Dget_space(ds.id), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 1 || rank > 2) fail(path, fmt::format("dataset '{}' has rank {}, expected 1 or 2", name, rank));
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space.id, dims, nullptr);
  if (cols) *cols = static_cast<std::size_t>(rank == 2 ? dims[1] : 1);
  std::vector<T> out(static_cast<std::size_t>(dims[0] * (rank == 2 ? dims[1] : 1)));
  if (!out.empty() && H5Dread(ds.id, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(path, fmt::format("cannot read dataset '{}'", name));
  return out;
}

hid_t open_object(hid_t file, const std::string& path, const std::string& object) {
  hid_t obj = H5Oopen(file, object.c_str(), H5P_DEFAULT);
  if (obj < 0) fail(path, fmt::format("no object '{}'", object));
  return obj;
}

void write_attribute(hid_t file, const std::string& path, const std::string& object, const std::string& key,
                     hid_t type, const void* value) {
  QuietErrors quiet;
  Handle obj(open_object(file, path, object), H5Oclose);
  if (H5Aexists(obj.id, key.c_str()) > 0) H5Adelete(obj.id, key.c_str());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj.id, key.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (attr.id < 0 || H5Awrite(attr.id, type, value) < 0)
    fail(path, fmt::format("cannot write attribute '{}' of '{}'", key, object));
}

}  // namespace

Hdf5File::Hdf5File(const std::string& path, Mode mode) : path_(path) {
  QuietErrors quiet;
  switch (mode) {
    case Mode::Create: file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT); break;
    case Mode::ReadOnly: file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT); break;
    case Mode::ReadWrite: file_ = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT); break;
  }
  if (file_ < 0) fail(path, mode == Mode::Create ? "cannot be created" : "cannot be opened (missing or not HDF5)");
}

Hdf5File::~Hdf5File() {
  if (file_ >= 0) H5Fclose(file_);
}

bool Hdf5File::exists(const std::string& name) const {
  QuietErrors quiet;
  return H5Lexists(file_, name.c_str(), H5P_DEFAULT) > 0;
}

void Hdf5File::create_group(const std::string& name) {
  QuietErrors quiet;
  if (exists(name)) return;
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Handle g(H5Gcreate2(file_, name.c_str(), lcpl.id, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (g.id < 0) fail(path_, fmt::format("cannot create group '{}'", name));
}

void Hdf5File::write(const std::string& name, const std::vector<double>& d, std::size_t cols) { write_dataset(file_, path_, name, d, cols); }
void Hdf5File::write(const std::string& name, const std::vector<std::int64_t>& d, std::size_t cols) { write_dataset(file_, path_, name, d, cols); }
void Hdf5File::write(const std::string& name, const std::vector<std::uint32_t>& d, std::size_t cols) { write_dataset(file_, path_, name, d, cols); }
std::vector<double> Hdf5File::read_double(const std::string& name, std::size_t* cols) const { return read_dataset<double>(file_, path_, name, cols); }
std::vector<std::int64_t> Hdf5File::read_int64(const std::string& name, std::size_t* cols) const { return read_dataset<std::int64_t>(file_, path_, name, cols); }
std::vector<std::uint32_t> Hdf5File::read_uint32(const std::string& name, std::size_t* cols) const { return read_dataset<std::uint32_t>(file_, path_, name, cols); }

void Hdf5File::set_attribute(const std::string& object, const std::string& key, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id, value.size() + 1);
  H5Tset_strpad(type.id, H5T_STR_NULLTERM);
  write_attribute(file_, path_, object, key, type.id, value.c_str());
}
void Hdf5File::set_attribute(const std::string& object, const std::string& key, double value) {
  write_attribute(file_, path_, object, key, H5T_NATIVE_DOUBLE, &value);
}
void Hdf5File::set_attribute(const std::string& object, const std::string& key, std::int64_t value) {
  write_attribute(file_, path_, object, key, H5T_NATIVE_INT64, &value);
}

std::string Hdf5File::string_attribute(const std::string& object, const std::string& key) const {
  QuietErrors quiet;
  Handle obj(open_object(file_, path_, object), H5Oclose);
  Handle attr(H5Aopen(obj.id, key.c_str(), H5P_DEFAULT), H5Aclose);
  if (attr.id < 0) fail(path_, fmt::format("no attribute '{}' on '{}'", key, object));
  Handle type(H5Aget_type(attr.id), H5Tclose);
  if (H5Tget_class(type.id) != H5T_STRING) fail(path_, fmt::format("attribute '{}' of '{}' is not a string", key, object));
  std::string s(H5Tget_size(type.id), '\0');
  Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.id, s.size());
  if (H5Aread(attr.id, mem.id, s.data()) < 0) fail(path_, fmt::format("cannot read attribute '{}'", key));
  s.resize(s.find('\0') == std::string::npos ? s.size() : s.find('\0'));
  return s;
}

double Hdf5File::double_attribute(const std::string& object, const std::string& key) const {
  QuietErrors quiet;
  Handle obj(open_object(file_, path_, object), H5Oclose);
  Handle attr(H5Aopen(obj.id, key.c_str(), H5P_DEFAULT), H5Aclose);
  double v = 0;
  if (attr.id < 0 || H5Aread(attr.id, H5T_NATIVE_DOUBLE, &v) < 0) fail(path_, fmt::format("no numeric attribute '{}' on '{}'", key, object));
  return v;
}

std::int64_t Hdf5File::int_attribute(const std::string& object, const std::string& key) const {
  QuietErrors quiet;
  Handle obj(open_object(file_, path_, object), H5Oclose);
  Handle attr(H5Aopen(obj.id, key.c_str(), H5P_DEFAULT), H5Aclose);
  std::int64_t v = 0;
  if (attr.id < 0 || H5Aread(attr.id, H5T_NATIVE_INT64, &v) < 0) fail(path_, fmt::format("no integer attribute '{}' on '{}'", key, object));
  return v;
}

void Hdf5File::flush() { H5Fflush(file_, H5F_SCOPE_GLOBAL); }

}  // namespace rockdem
