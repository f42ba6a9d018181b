#include "io/h5file.hpp"

#include <algorithm>
#include <cstring>

namespace chute {

namespace {
struct Silence {  // HDF5 prints its own error stack otherwise; we report our own messages
  Silence() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const Silence silence_once;

struct Hid {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Hid() {
    if (id >= 0) close(id);
  }
};
}  // namespace

H5File H5File::create(const std::string& path) {
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw H5Error("cannot create HDF5 file '" + path + "'");
  return H5File(f, path);
}

H5File H5File::open_read(const std::string& path) {
  if (H5Fis_hdf5(path.c_str()) <= 0) throw H5Error("'" + path + "' is not a readable HDF5 file");
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw H5Error("cannot open HDF5 file '" + path + "'");
  return H5File(f, path);
}

H5File::~H5File() {
  if (id_ >= 0) H5Fclose(id_);
}

void H5File::group(const std::string& path) {
  if (exists(path)) return;
  Hid lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  Hid g{H5Gcreate2(id_, path.c_str(), lcpl.id, H5P_DEFAULT, H5P_DEFAULT), H5Gclose};
  if (g.id < 0) throw H5Error("cannot create group " + path + " in " + path_);
}

bool H5File::exists(const std::string& path) const {
  if (path == "/") return true;
  // Check each prefix: H5Lexists fails on a missing intermediate link.
  std::size_t pos = 1;
  while (true) {
    auto next = path.find('/', pos);
    const std::string pre = path.substr(0, next);
    if (H5Lexists(id_, pre.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

void H5File::write_raw(const std::string& path, hid_t type, const void* data, std::size_t n,
                       std::size_t cols) {
  const auto slash = path.rfind('/');
  if (slash != std::string::npos && slash > 0) group(path.substr(0, slash));
  hsize_t dims[2] = {cols ? n / cols : 0, cols};
  const int rank = cols == 1 ? 1 : 2;
  Hid space{H5Screate_simple(rank, dims, nullptr), H5Sclose};
  Hid dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
  if (n >= 4096) {
    hsize_t chunk[2] = {std::min<hsize_t>(dims[0], 65536), cols};
    H5Pset_chunk(dcpl.id, rank, chunk);
    H5Pset_shuffle(dcpl.id);
    H5Pset_deflate(dcpl.id, 4);
  }
  Hid ds{H5Dcreate2(id_, path.c_str(), type, space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) throw H5Error("cannot create dataset " + path + " in " + path_);
  if (n && H5Dwrite(ds.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw H5Error("cannot write dataset " + path + " in " + path_);
}

void H5File::write(const std::string& p, const std::vector<double>& v, std::size_t c) { write_raw(p, H5T_NATIVE_DOUBLE, v.data(), v.size(), c); }
void H5File::write(const std::string& p, const std::vector<std::int32_t>& v, std::size_t c) { write_raw(p, H5T_NATIVE_INT32, v.data(), v.size(), c); }
void H5File::write(const std::string& p, const std::vector<std::int64_t>& v, std::size_t c) { write_raw(p, H5T_NATIVE_INT64, v.data(), v.size(), c); }
void H5File::write(const std::string& p, const std::vector<std::uint8_t>& v, std::size_t c) { write_raw(p, H5T_NATIVE_UINT8, v.data(), v.size(), c); }
void H5File::write(const std::string& p, const std::vector<std::int8_t>& v, std::size_t c) { write_raw(p, H5T_NATIVE_INT8, v.data(), v.size(), c); }

std::size_t H5File::read_raw_size(const std::string& path) const {
  if (!exists(path)) throw H5Error(path_ + ": missing dataset " + path);
  Hid ds{H5Dopen2(id_, path.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) throw H5Error(path_ + ": cannot open dataset " + path);
  Hid sp{H5Dget_space(ds.id), H5Sclose};
  const hssize_t n = H5Sget_simple_extent_npoints(sp.id);
  if (n < 0) throw H5Error(path_ + ": corrupt dataspace in " + path);
  return static_cast<std::size_t>(n);
}

void H5File::read_raw(const std::string& path, hid_t type, void* data) const {
  Hid ds{H5Dopen2(id_, path.c_str(), H5P_DEFAULT), H5Dclose};
  if (H5Dread(ds.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw H5Error(path_ + ": cannot read dataset " + path + " (corrupt or truncated file?)");
}

template <class T>
std::vector<T> H5File::read_vec(const std::string& path, hid_t type, std::size_t expect) const {
  const std::size_t n = read_raw_size(path);
  if (n > max_elems) throw H5Error(path_ + ": dataset " + path + " is implausibly large");
  // Deflate compresses at most ~1032:1, so a dataset cannot hold much more than that many
  // times the file's size: a corrupt dataspace is refused before anything is allocated.
  hsize_t file_bytes = 0;
  if (H5Fget_filesize(id_, &file_bytes) < 0) throw H5Error(path_ + ": cannot get the file size");
  if (double(n) * sizeof(T) > 1100.0 * double(file_bytes) + double(1 << 20))
    throw H5Error(path_ + ": dataset " + path + " claims " + std::to_string(n) +
                  " values, more than a file of " + std::to_string(file_bytes) + " bytes can hold");
  if (expect != SIZE_MAX && n != expect)
    throw H5Error(path_ + ": dataset " + path + " has " + std::to_string(n) + " values, expected " +
                  std::to_string(expect));
  std::vector<T> v(n);
  if (n) read_raw(path, type, v.data());
  return v;
}

std::vector<double> H5File::read_f64(const std::string& p, std::size_t e) const { return read_vec<double>(p, H5T_NATIVE_DOUBLE, e); }
std::vector<std::int32_t> H5File::read_i32(const std::string& p, std::size_t e) const { return read_vec<std::int32_t>(p, H5T_NATIVE_INT32, e); }
std::vector<std::int64_t> H5File::read_i64(const std::string& p, std::size_t e) const { return read_vec<std::int64_t>(p, H5T_NATIVE_INT64, e); }
std::vector<std::uint8_t> H5File::read_u8(const std::string& p, std::size_t e) const { return read_vec<std::uint8_t>(p, H5T_NATIVE_UINT8, e); }
std::vector<std::int8_t> H5File::read_i8(const std::string& p, std::size_t e) const { return read_vec<std::int8_t>(p, H5T_NATIVE_INT8, e); }

namespace {
hid_t open_obj(hid_t f, const std::string& obj) { return H5Oopen(f, obj.c_str(), H5P_DEFAULT); }
}  // namespace

void H5File::attr(const std::string& obj, const std::string& name, double v) {
  Hid o{open_obj(id_, obj), H5Oclose};
  Hid sp{H5Screate(H5S_SCALAR), H5Sclose};
  if (H5Aexists(o.id, name.c_str()) > 0) H5Adelete(o.id, name.c_str());
  Hid a{H5Acreate2(o.id, name.c_str(), H5T_NATIVE_DOUBLE, sp.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  H5Awrite(a.id, H5T_NATIVE_DOUBLE, &v);
}
void H5File::attr(const std::string& obj, const std::string& name, std::int64_t v) {
  Hid o{open_obj(id_, obj), H5Oclose};
  Hid sp{H5Screate(H5S_SCALAR), H5Sclose};
  if (H5Aexists(o.id, name.c_str()) > 0) H5Adelete(o.id, name.c_str());
  Hid a{H5Acreate2(o.id, name.c_str(), H5T_NATIVE_INT64, sp.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  H5Awrite(a.id, H5T_NATIVE_INT64, &v);
}
void H5File::attr(const std::string& obj, const std::string& name, const std::string& v) {
  Hid o{open_obj(id_, obj), H5Oclose};
  Hid sp{H5Screate(H5S_SCALAR), H5Sclose};
  Hid t{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(t.id, v.size() + 1);
  if (H5Aexists(o.id, name.c_str()) > 0) H5Adelete(o.id, name.c_str());
  Hid a{H5Acreate2(o.id, name.c_str(), t.id, sp.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  H5Awrite(a.id, t.id, v.c_str());
}

bool H5File::has_attr(const std::string& obj, const std::string& name) const {
  if (!exists(obj)) return false;
  Hid o{open_obj(id_, obj), H5Oclose};
  return o.id >= 0 && H5Aexists(o.id, name.c_str()) > 0;
}

double H5File::attr_f64(const std::string& obj, const std::string& name) const {
  if (!has_attr(obj, name)) throw H5Error(path_ + ": missing attribute " + obj + "@" + name);
  Hid o{open_obj(id_, obj), H5Oclose};
  Hid a{H5Aopen(o.id, name.c_str(), H5P_DEFAULT), H5Aclose};
  double v = 0;
  if (H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) < 0) throw H5Error(path_ + ": bad attribute " + name);
  return v;
}
std::int64_t H5File::attr_i64(const std::string& obj, const std::string& name) const {
  if (!has_attr(obj, name)) throw H5Error(path_ + ": missing attribute " + obj + "@" + name);
  Hid o{open_obj(id_, obj), H5Oclose};
  Hid a{H5Aopen(o.id, name.c_str(), H5P_DEFAULT), H5Aclose};
  std::int64_t v = 0;
  if (H5Aread(a.id, H5T_NATIVE_INT64, &v) < 0) throw H5Error(path_ + ": bad attribute " + name);
  return v;
}
std::string H5File::attr_str(const std::string& obj, const std::string& name) const {
  if (!has_attr(obj, name)) throw H5Error(path_ + ": missing attribute " + obj + "@" + name);
  Hid o{open_obj(id_, obj), H5Oclose};
  Hid a{H5Aopen(o.id, name.c_str(), H5P_DEFAULT), H5Aclose};
  Hid t{H5Aget_type(a.id), H5Tclose};
  const std::size_t sz = H5Tget_size(t.id);
  if (sz > (1u << 24)) throw H5Error(path_ + ": attribute " + name + " is implausibly large");
  std::string s(sz, '\0');
  Hid mt{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(mt.id, sz);
  if (H5Aread(a.id, mt.id, s.data()) < 0) throw H5Error(path_ + ": bad attribute " + name);
  s.resize(std::strlen(s.c_str()));
  return s;
}

void H5File::flush() { H5Fflush(id_, H5F_SCOPE_GLOBAL); }

}  // namespace chute
