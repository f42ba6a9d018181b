#include "io/checkpoint.hpp"
#include "io/output_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

#include "io/archive_h5.hpp"
#include "io/file_seal.hpp"
#include "io/state_file.hpp"

namespace chute {

namespace fs = std::filesystem;

namespace {
const char* const kFormat = "chutelab-checkpoint";

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "\n" : "") + v[i];
  return s;
}
std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  if (s.empty()) return v;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) v.push_back(line);
  return v;
}

void check_observer_name(const std::string& n) {
  if (n.empty() || n.find('/') != std::string::npos || n.find('\n') != std::string::npos || n == "." || n == "..")
    throw std::runtime_error("observer name '" + n + "' cannot name a checkpoint group");
}

void fsync_dir(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

H5File open_verified(const std::string& path) {
  try {
    verify_seal(path);  // before libhdf5 reads a byte of it
    return H5File::open_read(path);
  } catch (const std::exception& e) {
    throw CheckpointError("checkpoint refused: " + std::string(e.what()));
  }
}
}  // namespace

std::string checkpoint_file_name(std::int64_t step) {
  char b[40];
  std::snprintf(b, sizeof b, "ckpt-%012lld.h5", static_cast<long long>(step));
  return b;
}

void write_checkpoint(const std::string& path, const EngineState& s, const RunRecord& run,
                      const std::vector<const Checkpointable*>& observers) {
  auto write = [&](const std::string& tmp) {
    {
      H5File f = H5File::create(tmp);
      write_state(f, s, StateMeta{run.box, run.theta_deg, run.z_base, run.scene_toml});
      f.group("/checkpoint");
      f.attr("/checkpoint", "format", std::string(kFormat));
      f.attr("/checkpoint", "format_version", kCheckpointFormatVersion);
      f.attr("/checkpoint", "chutelab_version", std::string(CHUTELAB_VERSION));
      f.attr("/checkpoint", "seed", static_cast<std::int64_t>(run.seed));
      f.attr("/checkpoint", "threads", run.threads);
      f.attr("/checkpoint", "stage", run.stage);
      f.attr("/checkpoint", "stage_start_step", run.stage_start_step);
      f.attr("/checkpoint", "stage_end", join(run.stage_end));
      f.attr("/checkpoint", "base_source", run.base_source);
      f.attr("/checkpoint", "base_build_s", run.base_build_s);
      f.attr("/checkpoint", "resumes", run.resumes);
      f.attr("/checkpoint", "cpu_s", run.cpu_s);
      f.attr("/checkpoint", "wall_s", run.wall_s);
      std::vector<std::string> names;
      f.group("/observers");
      for (const Checkpointable* o : observers) {
        const std::string n = o->name();
        check_observer_name(n);
        if (std::find(names.begin(), names.end(), n) != names.end())
          throw std::runtime_error("two observers are named '" + n + "'");
        names.push_back(n);
        f.group("/observers/" + n);
        H5Archive a(f, "/observers/" + n);
        o->save(a);
      }
      f.attr("/observers", "names", join(names));
      f.flush();
    }  // closed: every byte is in the file before it is sealed
    seal_file(tmp);
  };
  try {
    write_atomic(path, write);
    fsync_dir(fs::path(path).parent_path());
  } catch (const DiskFullError&) {
    throw;  // the older checkpoints are intact: the run stops, --resume continues it
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write checkpoint '" + path + "': " + e.what());
  }
}

CheckpointReader::CheckpointReader(const std::string& path) : path_(path), f_(open_verified(path)) {
  auto refuse = [&](const std::string& why) { throw CheckpointError("checkpoint '" + path + "' refused: " + why); };
  try {
    if (!f_.exists("/checkpoint") || !f_.has_attr("/checkpoint", "format") ||
        f_.attr_str("/checkpoint", "format") != kFormat)
      refuse("it is not a ChuteLab checkpoint");
    const auto ver = f_.attr_i64("/checkpoint", "format_version");
    if (ver != kCheckpointFormatVersion)
      refuse("it has checkpoint format version " + std::to_string(ver) + "; this ChuteLab (" +
             CHUTELAB_VERSION + ") reads version " + std::to_string(kCheckpointFormatVersion));
    StateMeta meta;
    state_ = read_state(f_, path, &meta);
    run_.scene_toml = meta.scene_toml;
    run_.box = meta.box;
    run_.theta_deg = meta.theta_deg;
    run_.z_base = meta.z_base;
    run_.seed = static_cast<std::uint64_t>(f_.attr_i64("/checkpoint", "seed"));
    run_.threads = f_.attr_i64("/checkpoint", "threads");
    run_.stage = f_.attr_i64("/checkpoint", "stage");
    run_.stage_start_step = f_.attr_i64("/checkpoint", "stage_start_step");
    run_.stage_end = split(f_.attr_str("/checkpoint", "stage_end"));
    run_.base_source = f_.attr_str("/checkpoint", "base_source");
    run_.base_build_s = f_.attr_f64("/checkpoint", "base_build_s");
    run_.resumes = f_.attr_i64("/checkpoint", "resumes");
    for (auto [name, v] : {std::pair{"cpu_s", &run_.cpu_s}, std::pair{"wall_s", &run_.wall_s}})
      *v = f_.has_attr("/checkpoint", name) ? f_.attr_f64("/checkpoint", name) : 0.0;
    if (run_.threads < 1 || run_.threads > 4096 || run_.stage < 0 || run_.stage > (1 << 20) ||
        run_.stage_start_step < 0 || run_.stage_start_step > state_.step ||
        run_.stage_end.size() != static_cast<std::size_t>(run_.stage) || run_.resumes < 0 || !(run_.cpu_s >= 0) || !(run_.wall_s >= 0) ||
        !(run_.box.lx > 0) || !(run_.box.ly > 0) || !std::isfinite(run_.z_base))
      refuse("its protocol position or run record is inconsistent");
    if (!f_.exists("/observers")) refuse("it has no observers group");
    observers_ = split(f_.attr_str("/observers", "names"));
    for (const auto& n : observers_) {
      check_observer_name(n);
      if (!f_.exists("/observers/" + n)) refuse("it lists observer '" + n + "' but holds no data for it");
    }
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    refuse(e.what());
  }
}

void CheckpointReader::load(Checkpointable& o) {
  const std::string n = o.name();
  if (std::find(observers_.begin(), observers_.end(), n) == observers_.end())
    throw CheckpointError("checkpoint '" + path_ + "' refused: it holds no data for observer '" + n + "'");
  try {
    const H5Archive a(f_, "/observers/" + n);
    o.load(a);
  } catch (const std::exception& e) {
    throw CheckpointError("checkpoint '" + path_ + "' refused: observer '" + n + "' cannot be restored: " + e.what());
  }
}

void CheckpointReader::load_all(const std::vector<Checkpointable*>& obs) {
  std::set<std::string> want, have(observers_.begin(), observers_.end());
  for (auto* o : obs) want.insert(o->name());
  if (want != have || have.size() != observers_.size()) {
    std::string w, h;
    for (auto& s : want) w += " " + s;
    for (auto& s : observers_) h += " " + s;
    throw CheckpointError("checkpoint '" + path_ + "' refused: it holds the observers [" + h +
                          " ] but this run has [" + w + " ]");
  }
  for (auto* o : obs) load(*o);
}

std::vector<std::string> list_checkpoints(const std::string& dir) {
  static const std::regex name(R"(ckpt-[0-9]{12}\.h5)");
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec) && std::regex_match(it->path().filename().string(), name))
      out.push_back(it->path().string());
  std::sort(out.begin(), out.end(), std::greater<>());  // zero-padded: by name = by step
  return out;
}

void prune_checkpoints(const std::string& dir, std::size_t keep) {
  static const std::regex tmp(R"(ckpt-[0-9]{12}\.h5\.tmp[0-9]*)");
  const auto all = list_checkpoints(dir);
  std::vector<fs::path> doomed(all.begin() + std::min(keep, all.size()), all.end());
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (std::regex_match(it->path().filename().string(), tmp)) doomed.push_back(it->path());
  for (const auto& p : doomed) fs::remove(p, ec);
}

}  // namespace chute
