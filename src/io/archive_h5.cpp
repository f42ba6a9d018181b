#include "io/archive_h5.hpp"

namespace chute {

H5Archive::H5Archive(H5File& f, std::string group) : f_(f), group_(std::move(group)) {}

std::string H5Archive::path(const std::string& name) const {
  if (name.empty() || name.front() == '/' || name.find("//") != std::string::npos || name.back() == '/')
    throw H5Error("archive entry name '" + name + "' is not a relative path");
  return group_ + "/" + name;
}

void H5Archive::put(const std::string& name, const std::vector<double>& v) {
  const std::string p = path(name);
  if (f_.exists(p)) throw H5Error("archive entry " + p + " written twice");
  f_.write(p, v);
}

std::vector<double> H5Archive::get(const std::string& name) const {
  const std::string p = path(name);
  if (!f_.exists(p)) throw H5Error("checkpoint has no entry " + p);
  return f_.read_f64(p);
}

bool H5Archive::has(const std::string& name) const { return f_.exists(path(name)); }

}  // namespace chute
