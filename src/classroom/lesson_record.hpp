#pragma once
// What a lesson has shown so far, for the page's charts: the depth averages of every frame
// against time (thinned to a bounded length, so a long lesson still fits), each change of the
// flow marked with its time, and the paradox panel: for every (μ, θ, e_n) the class has
// visited, the steady averages with block-jackknife errors, once the flow has settled there
// (the regime judge of the profile module on ⟨V_x⟩ and the kinetic energy since the change).
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "measure/layer_averages.hpp"
#include "measure/regime.hpp"

namespace chute {

struct LessonEvent {
  double t;
  std::string what, source;  // the command line, and who gave it (stdin, web, replay)
};

struct ParadoxOptions {
  RegimeParams regime;        // when a visit counts as steady
  int blocks = 8;             // jackknife blocks of the steady window
  std::int64_t block_frames = 5;  // frames per block at least
};

class LessonRecord {
 public:
  LessonRecord(const LayerEstimator& est, ParadoxOptions opt, std::size_t max_points = 4000);

  // A frame: s must carry contacts. ke is the kinetic energy per flowing grain.
  void frame(const Snapshot& s, const LayerAverages& now, double ke);
  // The flow's parameters changed (or it was reset): a new visit starts at time t.
  void change(double t, double mu, double theta_deg, double e_n);
  void event(double t, const std::string& what, const std::string& source);

  nlohmann::json series_json() const;   // {t:[], vx:[], T:[], Zc:[], chi:[]}
  nlohmann::json events_json() const;
  nlohmann::json paradox_json() const;  // {status, points:[...]}
  const std::vector<LessonEvent>& events() const { return events_; }

 private:
  struct Visit {
    double mu = 0, theta = 0, e_n = 0, t_change = 0, t_steady = 0;
    bool steady = false;
    std::vector<double> t, ke, vx;  // frames since the change, for the regime judge
    std::unique_ptr<LayerWindow> window;
  };
  struct Point {
    double mu, theta, e_n;
    LayerWindow::Result r;
  };
  void keep_point(const Visit& v);
  void thin();

  const LayerEstimator& est_;
  ParadoxOptions opt_;
  std::size_t max_points_;
  std::vector<LayerAverages> series_;
  std::vector<LessonEvent> events_;
  Visit visit_;
  bool have_visit_ = false;
  std::vector<Point> points_;
  std::string status_;
};

}  // namespace chute
