#pragma once
#include "test_paths.hpp"
// Helpers for tests that run the real `chutelab` binary: tiny scenes, child processes that
// can be killed, and a bit-for-bit comparison of two HDF5 files.
#include <fcntl.h>
#include <hdf5.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tiny_chute.hpp"

extern char** environ;

namespace chute::testing_util {

namespace fs = std::filesystem;

// A fresh, empty folder for one test (removed by the caller when it wants).
inline std::string fresh_dir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("chutelab-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// Bases are cached across tests and test runs: one pour for every tiny scene.
inline std::string base_cache_dir() { return (fs::path(::testing::TempDir()) / "chutelab-test-bases").string(); }

// A tiny chute (6 x 6 d, H = 3 d: 108 flowing grains on ~140 base grains, soft grains).
inline std::string tiny_scene(double erase = 2.0, double relax = 2.0, double measure = 2.0) {
  std::ostringstream o;
  o << "[base]\ncache_dir = \"" << base_cache_dir() << "\"\n[protocol]\nerase_duration = " << erase
    << "\nrelax_duration = " << relax << "\nmeasure_duration = " << measure;
  return testing::tiny_chute(3.0, o.str());
}

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}
inline std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}
// Whether a command's output says s.
inline bool has(const std::string& out, const std::string& s) { return out.find(s) != std::string::npos; }
// A folder's entries, sorted, to see that a refused command changed nothing.
inline std::vector<std::string> listing(const std::string& dir) {
  std::vector<std::string> v;
  for (auto& e : fs::recursive_directory_iterator(dir)) v.push_back(e.path().string());
  std::sort(v.begin(), v.end());
  return v;
}

// Waits (up to timeout) until pred() is true; returns whether it became true.
template <class P>
bool wait_for(P pred, double timeout_s, double poll_s = 0.005) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
  return pred();
}

struct Limits {
  rlim_t fsize = RLIM_INFINITY;  // RLIMIT_FSIZE for the child: a "full disk"
};

// A child `chutelab` with stdout + stderr to a file.
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::string& log, Limits lim = {}) : log_(log) {
    std::vector<std::string> full{test_paths::binary};
    full.insert(full.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : full) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      if (lim.fsize != RLIM_INFINITY) {
        ::signal(SIGXFSZ, SIG_IGN);  // writes past the limit fail with EFBIG instead
        struct rlimit r{lim.fsize, lim.fsize};
        ::setrlimit(RLIMIT_FSIZE, &r);
      }
      // Threads that sleep at once at a barrier: a loaded test machine stays usable.
      ::setenv("OMP_WAIT_POLICY", "passive", 0);
      ::execve(argv[0], argv.data(), environ);
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !done_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  bool running() {
    if (done_) return false;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      done_ = true;
      status_ = st;
    }
    return !done_;
  }
  void signal(int sig) { ::kill(pid_, sig); }
  // Exit code, or 128 + signal.
  int wait() {
    if (!done_) {
      ::waitpid(pid_, &status_, 0);
      done_ = true;
    }
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
  }
  std::string output() const { return read_file(log_); }

 private:
  pid_t pid_ = -1;
  std::string log_;
  bool done_ = false;
  int status_ = 0;
};

// Runs chutelab to the end (killed after timeout_s: 124); returns its exit code and (in out)
// what it printed.
inline int run_cli(const std::vector<std::string>& args, std::string* out = nullptr, Limits lim = {},
                   double timeout_s = 300) {
  const std::string log = fresh_dir("log") + "/out.txt";
  Child c(args, log, lim);
  const bool ended = wait_for([&] { return !c.running(); }, timeout_s, 0.002);
  if (!ended) c.signal(SIGKILL);
  const int rc = ended ? c.wait() : (c.wait(), 124);
  if (out) *out = c.output();
  fs::remove_all(fs::path(log).parent_path());
  return rc;
}

// A run folder made once per binary and scene and shared by the test processes that need it
// (ctest runs every test in its own process; a lock keeps parallel ones from racing). Returns
// the folder, or "" when the run failed (its output in *out).
inline std::string shared_run(const std::string& name, const std::string& scene_text,
                              const std::vector<std::string>& args, std::string* out) {
  std::error_code ec;
  const auto bin_time = fs::last_write_time(test_paths::binary, ec).time_since_epoch().count();
  const std::size_t key = std::hash<std::string>{}(scene_text + "|" + std::to_string(bin_time) + "|" +
                                                   std::to_string(fs::file_size(test_paths::binary, ec)));
  const fs::path base = fs::path(::testing::TempDir()) / ("chutelab-shared-" + name + "-" + std::to_string(key));
  const int lock = ::open((base.string() + ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ::flock(lock, LOCK_EX);
  std::string result;
  if (fs::exists(base / "run" / "summary.json")) {
    result = (base / "run").string();
  } else {
    fs::remove_all(base);
    fs::create_directories(base);
    write_file((base / "scene.toml").string(), scene_text);
    std::vector<std::string> a{"run", (base / "scene.toml").string(), "-o", (base / "tmp").string()};
    a.insert(a.end(), args.begin(), args.end());
    if (run_cli(a, out) == 0) {
      fs::rename(base / "tmp", base / "run");
      result = (base / "run").string();
    }
  }
  ::flock(lock, LOCK_UN);
  ::close(lock);
  return result;
}

// ---- HDF5: every dataset and attribute of two files, compared byte for byte ----
namespace detail {
struct Walk {
  std::vector<std::string> objects;  // "/" and every group and dataset
  std::vector<bool> is_dataset;
};
inline herr_t collect(hid_t, const char* name, const H5O_info_t* info, void* op) {
  auto* w = static_cast<Walk*>(op);
  w->objects.push_back(std::strcmp(name, ".") == 0 ? std::string("/") : "/" + std::string(name));
  w->is_dataset.push_back(info->type == H5O_TYPE_DATASET);
  return 0;
}
// Raw bytes of a dataset or attribute, in its file type converted to the native one.
inline std::vector<unsigned char> dataset_bytes(hid_t f, const std::string& path) {
  hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  hid_t ft = H5Dget_type(d);
  hid_t nt = H5Tget_native_type(ft, H5T_DIR_ASCEND);
  hid_t sp = H5Dget_space(d);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp));
  std::vector<unsigned char> b(n * H5Tget_size(nt));
  if (n) H5Dread(d, nt, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.data());
  H5Sclose(sp);
  H5Tclose(nt);
  H5Tclose(ft);
  H5Dclose(d);
  return b;
}
struct Attrs {
  std::vector<std::pair<std::string, std::vector<unsigned char>>> v;
};
inline herr_t attr_op(hid_t loc, const char* name, const H5A_info_t*, void* op) {
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  hid_t ft = H5Aget_type(a);
  hid_t nt = H5Tget_native_type(ft, H5T_DIR_ASCEND);
  hid_t sp = H5Aget_space(a);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp));
  std::vector<unsigned char> b(n * H5Tget_size(nt));
  H5Aread(a, nt, b.data());
  static_cast<Attrs*>(op)->v.emplace_back(name, b);
  H5Sclose(sp);
  H5Tclose(nt);
  H5Tclose(ft);
  H5Aclose(a);
  return 0;
}
inline Attrs attributes(hid_t f, const std::string& obj) {
  Attrs at;
  hid_t o = H5Oopen(f, obj.c_str(), H5P_DEFAULT);
  hsize_t idx = 0;
  H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_INC, &idx, attr_op, &at);
  H5Oclose(o);
  return at;
}
}  // namespace detail

// Differences between two HDF5 files ("" when every object, dataset and attribute has the
// same name and the same bytes). Attributes named in skip_attrs are not compared.
inline std::string h5_differences(const std::string& a, const std::string& b,
                                  const std::vector<std::string>& skip_attrs = {}) {
  hid_t fa = H5Fopen(a.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t fb = H5Fopen(b.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (fa < 0 || fb < 0) {
    if (fa >= 0) H5Fclose(fa);
    if (fb >= 0) H5Fclose(fb);
    return "cannot open " + a + " or " + b;
  }
  detail::Walk wa, wb;
  H5Ovisit(fa, H5_INDEX_NAME, H5_ITER_INC, detail::collect, &wa);
  H5Ovisit(fb, H5_INDEX_NAME, H5_ITER_INC, detail::collect, &wb);
  std::string diff;
  if (wa.objects != wb.objects) diff += "different object lists; ";
  for (std::size_t k = 0; k < wa.objects.size(); ++k) {
    const std::string& o = wa.objects[k];
    if (diff.size() > 2000) break;
    if (wa.is_dataset[k] &&
        std::find(wb.objects.begin(), wb.objects.end(), o) != wb.objects.end() &&
        detail::dataset_bytes(fa, o) != detail::dataset_bytes(fb, o))
      diff += "dataset " + o + " differs; ";
    auto aa = detail::attributes(fa, o), ab = std::find(wb.objects.begin(), wb.objects.end(), o) != wb.objects.end()
                                                  ? detail::attributes(fb, o)
                                                  : detail::Attrs{};
    auto drop = [&](detail::Attrs& x) {
      x.v.erase(std::remove_if(x.v.begin(), x.v.end(),
                               [&](auto& p) {
                                 return std::find(skip_attrs.begin(), skip_attrs.end(), p.first) != skip_attrs.end();
                               }),
                x.v.end());
    };
    drop(aa);
    drop(ab);
    if (aa.v.size() != ab.v.size()) {
      diff += "attribute lists of " + o + " differ; ";
      continue;
    }
    for (std::size_t q = 0; q < aa.v.size(); ++q)
      if (aa.v[q] != ab.v[q]) diff += "attribute " + o + "@" + aa.v[q].first + " differs; ";
  }
  H5Fclose(fa);
  H5Fclose(fb);
  return diff;
}

// Number of datasets in a file (so a comparison is known to have compared something).
inline std::size_t h5_dataset_count(const std::string& path) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return 0;
  detail::Walk w;
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, detail::collect, &w);
  std::size_t n = 0;
  for (bool d : w.is_dataset) n += d;
  H5Fclose(f);
  return n;
}

}  // namespace chute::testing_util
