#pragma once
#include "test_paths.hpp"
// Shared helpers of the measurement tests: hand-built snapshots, and tiny scenes run through
// the real `chutelab` binary (bases cached in one temporary folder for all tests).
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "chute/incline.hpp"
#include "measure/snapshot.hpp"
#include "tiny_chute.hpp"

namespace chute::testing {

struct SnapFixture {
  Grains g;
  Box box;
  ModelParams model;
  EnergyTally energy;
  std::vector<ContactRecord> contacts;
  double rho = 6.0 / M_PI;  // unit grains have unit mass

  std::size_t add(double x, double y, double z, double r, bool fixed = false) {
    return g.add(Vec3(x, y, z), r, rho, fixed);
  }
  Snapshot snap(bool with_contacts = false, double t = 0.0, bool measuring = true, double z_base = 0.0,
                double theta = 0.0) const {
    return Snapshot{{g, box, model, t, 0, incline_gravity(theta), with_contacts ? &contacts : nullptr, energy, 0.0},
                    theta, z_base, "measure", measuring};
  }
};

inline std::string temp_dir(const std::string& tag) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("chutelab-test-" + tag + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(p);
  return p.string();
}

inline std::string shared_cache_dir() {
  const auto p = std::filesystem::temp_directory_path() / ("chutelab-test-bases-" + std::to_string(::getuid()));
  std::filesystem::create_directories(p);
  return p.string();
}

// Writes a scene (TOML body) with base.cache_dir set to the shared cache; returns its path.
inline std::string write_scene(const std::string& dir, const std::string& name, const std::string& body) {
  const std::string path = dir + "/" + name + ".toml";
  std::ofstream f(path);
  f << body << "\n[base]\ncache_dir = \"" << shared_cache_dir() << "\"\n";
  return path;
}

// Runs `chutelab ARGS` quietly; returns the exit code.
inline int run_chutelab(const std::string& args) {
  const std::string cmd = std::string(test_paths::binary) + " " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

// A run of `scene_body` shared by every test that asks for the same scene with the same
// binary: run once into a cache folder (under a lock, so parallel tests wait for it), then
// reused. Returns the run folder ("" if the run failed).
inline std::string cached_run(const std::string& name, const std::string& scene_body,
                              const std::string& extra_args = "-j 1") {
  struct stat st {};
  ::stat(test_paths::binary, &st);
  const std::string key = scene_body + extra_args + std::to_string(st.st_mtime) + std::to_string(st.st_size);
  std::ostringstream h;
  h << std::hex << std::hash<std::string>{}(key);
  const auto root = std::filesystem::temp_directory_path() / ("chutelab-test-runs-" + std::to_string(::getuid()));
  std::filesystem::create_directories(root);
  const std::string dir = (root / (name + "-" + h.str())).string();
  const int lock = ::open((dir + ".lock").c_str(), O_CREAT | O_RDWR, 0644);
  if (lock >= 0) ::flock(lock, LOCK_EX);
  std::string out = dir;
  if (!std::filesystem::exists(dir + "/summary.json")) {
    const std::string scene = write_scene(root.string(), name + "-" + h.str(), scene_body);
    std::error_code ec;
    std::filesystem::remove_all(dir + ".tmp", ec);
    if (run_chutelab("run " + scene + " -o " + dir + ".tmp -q " + extra_args) == 0) {
      std::filesystem::remove_all(dir, ec);
      std::filesystem::rename(dir + ".tmp", dir);
    } else {
      out.clear();
    }
  }
  if (lock >= 0) {
    ::flock(lock, LOCK_UN);
    ::close(lock);
  }
  return out;
}

// Columns of a CSV file with a header line, by name (numbers; "nan" gives NaN).
inline std::vector<std::vector<double>> read_csv_columns(const std::string& path,
                                                          const std::vector<std::string>& names) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) head.push_back(c);
  }
  std::vector<int> idx;
  for (const auto& n : names) {
    int k = -1;
    for (std::size_t q = 0; q < head.size(); ++q)
      if (head[q] == n) k = static_cast<int>(q);
    idx.push_back(k);
  }
  std::vector<std::vector<double>> cols(names.size());
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    for (std::size_t q = 0; q < names.size(); ++q)
      cols[q].push_back(idx[q] >= 0 && idx[q] < static_cast<int>(cells.size()) ? std::stod(cells[idx[q]]) : NAN);
  }
  return cols;
}

}  // namespace chute::testing
