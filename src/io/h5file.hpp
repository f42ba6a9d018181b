#pragma once
// A thin RAII layer over the HDF5 C API: files, groups, datasets of doubles / ints / bytes with
// shape checks on read, and scalar or string attributes. Errors become exceptions.
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace chute {

struct H5Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class H5File {
 public:
  static H5File create(const std::string& path);  // truncates
  static H5File open_read(const std::string& path);
  H5File(H5File&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  H5File& operator=(H5File&&) = delete;
  ~H5File();

  void group(const std::string& path);  // creates (intermediate groups too)
  bool exists(const std::string& path) const;

  // Datasets: rows x cols (cols = 1 for vectors). Compressed when large.
  void write(const std::string& path, const std::vector<double>& v, std::size_t cols = 1);
  void write(const std::string& path, const std::vector<std::int32_t>& v, std::size_t cols = 1);
  void write(const std::string& path, const std::vector<std::int64_t>& v, std::size_t cols = 1);
  void write(const std::string& path, const std::vector<std::uint8_t>& v, std::size_t cols = 1);
  void write(const std::string& path, const std::vector<std::int8_t>& v, std::size_t cols = 1);
  // Reads a dataset, checking its element count against `expect` (if not SIZE_MAX) and
  // against max_elems before allocating.
  std::vector<double> read_f64(const std::string& path, std::size_t expect = SIZE_MAX) const;
  std::vector<std::int32_t> read_i32(const std::string& path, std::size_t expect = SIZE_MAX) const;
  std::vector<std::int64_t> read_i64(const std::string& path, std::size_t expect = SIZE_MAX) const;
  std::vector<std::uint8_t> read_u8(const std::string& path, std::size_t expect = SIZE_MAX) const;
  std::vector<std::int8_t> read_i8(const std::string& path, std::size_t expect = SIZE_MAX) const;

  void attr(const std::string& obj, const std::string& name, double v);
  void attr(const std::string& obj, const std::string& name, std::int64_t v);
  void attr(const std::string& obj, const std::string& name, const std::string& v);
  double attr_f64(const std::string& obj, const std::string& name) const;
  std::int64_t attr_i64(const std::string& obj, const std::string& name) const;
  std::string attr_str(const std::string& obj, const std::string& name) const;
  bool has_attr(const std::string& obj, const std::string& name) const;

  void flush();
  hid_t id() const { return id_; }
  static constexpr std::size_t max_elems = std::size_t(1) << 31;

 private:
  explicit H5File(hid_t id, std::string path) : id_(id), path_(std::move(path)) {}
  void write_raw(const std::string& path, hid_t type, const void* data, std::size_t n, std::size_t cols);
  std::size_t read_raw_size(const std::string& path) const;
  void read_raw(const std::string& path, hid_t type, void* data) const;
  template <class T>
  std::vector<T> read_vec(const std::string& path, hid_t type, std::size_t expect) const;
  hid_t id_;
  std::string path_;
};

}  // namespace chute
