#include "output_observers.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "grain_dataset.hpp"
#include "image.hpp"

namespace chute {

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

VtkOutputObserver::VtkOutputObserver(const std::string& run_dir, const VtkOutputOptions& o)
    : dir_(run_dir), opt_(o) {
  if (opt_.interval < 1) opt_.interval = 1;
}

void VtkOutputObserver::observe(const Snapshot& s) {
  const double eps = 1e-9 * std::max(1.0, s.time);
  if (s.time < opt_.from - eps || (opt_.until > 0 && s.time > opt_.until + eps)) return;
  const auto t0 = std::chrono::steady_clock::now();
  SeriesFrame f;
  f.index = frames_.empty() ? 0 : frames_.back().index + 1;
  f.time = s.time;
  if (opt_.grains) {
    f.grains = grains_file(f.index);
    write_vtu(dir_ + "/" + f.grains, grains_dataset(s, opt_.h_nominal), opt_.compressor);
  }
  if (opt_.contacts && s.contacts) {
    f.contacts = contacts_file(f.index);
    write_vtp(dir_ + "/" + f.contacts, contacts_dataset(s, opt_.h_nominal), opt_.compressor);
  }
  frames_.push_back(f);
  // Rewritten at every frame: a run stopped at any point leaves a complete collection.
  write_collections(dir_, frames_);
  write_s_ += since(t0);
}

void VtkOutputObserver::finish(const Snapshot&, nlohmann::json& summary) {
  summary["vtk_output"] = {{"frames", frames_.size()},
                           {"interval_steps", opt_.interval},
                           {"grains", opt_.grains},
                           {"contacts", opt_.contacts},
                           {"collection", "run.pvd"},
                           {"write_s", write_s_}};
}

void VtkOutputObserver::save(Archive& a) const {
  std::vector<double> idx, t, flags;
  for (const auto& f : frames_) {
    idx.push_back(f.index);
    t.push_back(f.time);
    flags.push_back((f.grains.empty() ? 0 : 1) + (f.contacts.empty() ? 0 : 2));
  }
  a.put("frame_index", idx);
  a.put("frame_time", t);
  a.put("frame_files", flags);
}

void VtkOutputObserver::load(const Archive& a) {
  frames_.clear();
  const auto idx = a.get("frame_index"), t = a.get("frame_time"), flags = a.get("frame_files");
  for (std::size_t k = 0; k < idx.size() && k < t.size() && k < flags.size(); ++k) {
    SeriesFrame f;
    f.index = int(idx[k]);
    f.time = t[k];
    const int fl = int(flags[k]);
    if (fl & 1) f.grains = grains_file(f.index);
    if (fl & 2) f.contacts = contacts_file(f.index);
    frames_.push_back(f);
  }
}

SnapshotObserver::SnapshotObserver(const std::string& run_dir, const SnapshotOptions& o)
    : dir_(run_dir), opt_(o), renderer_(std::make_unique<GrainRenderer>(o.render)) {
  if (opt_.interval < 1) opt_.interval = 1;
}

void SnapshotObserver::observe(const Snapshot& s) {
  const auto t0 = std::chrono::steady_clock::now();
  char name[128];
  std::snprintf(name, sizeof name, "/images/%s_%06d.png", to_string(opt_.render.color), count_);
  write_png(renderer_->render(grains_dataset(s, opt_.h_nominal)), dir_ + name);
  ++count_;
  render_s_ += since(t0);
}

void SnapshotObserver::finish(const Snapshot&, nlohmann::json& summary) {
  summary["snapshots"] = {{"images", count_},
                          {"interval_steps", opt_.interval},
                          {"color", to_string(opt_.render.color)},
                          {"render_s", render_s_}};
}

void SnapshotObserver::save(Archive& a) const { a.put("count", {double(count_)}); }
void SnapshotObserver::load(const Archive& a) {
  const auto c = a.get("count");
  count_ = c.empty() ? 0 : int(c[0]);
}

}  // namespace chute
