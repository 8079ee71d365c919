#pragma once
// A small RAII layer over the serial HDF5 C API: files, groups, 1-D/2-D datasets, attributes.
// Every failure throws rockdem::Hdf5Error naming the file and the object.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace rockdem {

class Hdf5Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Hdf5File {
 public:
  enum class Mode { Create, ReadOnly, ReadWrite };
  Hdf5File(const std::string& path, Mode mode);
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  const std::string& path() const { return path_; }
  bool exists(const std::string& name) const;
  void create_group(const std::string& name);  // creates intermediate groups too

  // Datasets: rows x cols doubles (cols = 1: a 1-D dataset), row-major.
  void write(const std::string& name, const std::vector<double>& data, std::size_t cols = 1);
  void write(const std::string& name, const std::vector<std::int64_t>& data, std::size_t cols = 1);
  void write(const std::string& name, const std::vector<std::uint32_t>& data, std::size_t cols = 1);
  std::vector<double> read_double(const std::string& name, std::size_t* cols = nullptr) const;
  std::vector<std::int64_t> read_int64(const std::string& name, std::size_t* cols = nullptr) const;
  std::vector<std::uint32_t> read_uint32(const std::string& name, std::size_t* cols = nullptr) const;

  // Attributes on an object ("/" for the file).
  void set_attribute(const std::string& object, const std::string& key, const std::string& value);
  void set_attribute(const std::string& object, const std::string& key, double value);
  void set_attribute(const std::string& object, const std::string& key, std::int64_t value);
  std::string string_attribute(const std::string& object, const std::string& key) const;
  double double_attribute(const std::string& object, const std::string& key) const;
  std::int64_t int_attribute(const std::string& object, const std::string& key) const;

  void flush();

 private:
  std::string path_;
  std::int64_t file_ = -1;  // hid_t
};

}  // namespace rockdem
