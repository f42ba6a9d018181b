#pragma once
// Observers that write what a user looks at during a run: the ParaView series (vtk/, run.pvd)
// and PNG snapshots (images/). Both only read snapshots; the trajectory is the same with or
// without them.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "grain_renderer.hpp"
#include "measure/observer.hpp"
#include "vtk_series.hpp"

namespace chute {

struct VtkOutputOptions {
  std::int64_t interval = 1;  // steps between frames
  bool grains = true, contacts = true;
  Compressor compressor = Compressor::ZLib;
  double h_nominal = 0;       // for the frames' field data (title of pictures)
  double from = 0, until = 0; // simulated times between which frames are written (until 0 = to the end)
};

class VtkOutputObserver : public Observer {
 public:
  VtkOutputObserver(const std::string& run_dir, const VtkOutputOptions& o);
  const char* name() const override { return "vtk_output"; }
  std::int64_t interval() const override { return opt_.interval; }
  bool needs_contacts() const override { return true; }
  void observe(const Snapshot& s) override;
  void finish(const Snapshot& s, nlohmann::json& summary) override;
  void save(Archive& a) const override;
  void load(const Archive& a) override;

  const std::vector<SeriesFrame>& frames() const { return frames_; }
  double write_seconds() const { return write_s_; }

 private:
  std::string dir_;
  VtkOutputOptions opt_;
  std::vector<SeriesFrame> frames_;
  double write_s_ = 0;
};

struct SnapshotOptions {
  std::int64_t interval = 1;  // steps between pictures
  RenderOptions render;
  double h_nominal = 0;
};

// images/<colour>_NNNNNN.png, N counting from 0.
class SnapshotObserver : public Observer {
 public:
  SnapshotObserver(const std::string& run_dir, const SnapshotOptions& o);  // RenderError if no OpenGL
  const char* name() const override { return "snapshots"; }
  std::int64_t interval() const override { return opt_.interval; }
  bool needs_contacts() const override { return true; }
  void observe(const Snapshot& s) override;
  void finish(const Snapshot& s, nlohmann::json& summary) override;
  void save(Archive& a) const override;
  void load(const Archive& a) override;

 private:
  std::string dir_;
  SnapshotOptions opt_;
  std::unique_ptr<GrainRenderer> renderer_;
  int count_ = 0;
  double render_s_ = 0;
};

}  // namespace chute
