#pragma once
// The checkpoint Archive (engine/checkpointable.hpp) over an HDF5 group: each named
// array is a dataset <group>/<name>. Names may contain '/' (sub-groups).
#include <string>

#include "io/h5file.hpp"
#include "engine/checkpointable.hpp"

namespace chute {

class H5Archive : public Archive {
 public:
  // group: an absolute path such as "/observers/profiles"; created on the first put.
  H5Archive(H5File& f, std::string group);
  void put(const std::string& name, const std::vector<double>& v) override;
  std::vector<double> get(const std::string& name) const override;  // throws H5Error if missing
  bool has(const std::string& name) const override;

 private:
  std::string path(const std::string& name) const;
  H5File& f_;
  std::string group_;
};

}  // namespace chute
