// `serve --panels`: several flows stepped together by simulated time (their clocks stay within
// a step of each other even when their time steps differ), and the lesson server in front of
// them: every panel listed in the state, a command for one panel changes that panel only, a
// panel that does not exist is a 4xx, and pause is the whole lesson's.
#include "classroom/lesson_server.hpp"  // first: Eigen's headers must come before httplib's <resolv.h> (its _res macro)

#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <cmath>
#include <thread>

#include <nlohmann/json.hpp>

#include "classroom/panel_lesson.hpp"
#include "live_fixture.hpp"

using namespace chute;
using namespace chute::testing;

namespace {
// A picture that says which μ it shows, so a test can tell the panels' pictures apart.
std::string fake_png(const Snapshot& s, const std::string&) {
  return std::string("\x89PNG\r\n\x1a\n", 8) + "mu=" + std::to_string(s.model.mu);
}

// Panels on copies of the shared steady flow, panel k at μ = mu[k] (and time step dt[k] when given).
struct Panels {
  std::vector<SteadyFlow> flows;
  std::unique_ptr<PanelLesson> lesson;
  std::string dir;

  Panels(const std::vector<double>& mu, PanelOptions po, const std::vector<double>& dt_scale = {}) {
    std::vector<std::unique_ptr<LiveSession>> sessions;
    po.dir = dir = temp_dir("panels");
    po.read_stdin = false;
    for (std::size_t k = 0; k < mu.size(); ++k) {
      flows.push_back(steady_flow());
      Engine& e = *flows.back().engine;
      ModelParams p = e.model();
      p.mu = mu[k];
      if (k < dt_scale.size()) p.dt *= dt_scale[k];
      e.set_model(p);
      const SteadyFlow& f = flows.back();
      LiveOptions lo;
      lo.theta_deg = 28.0;
      lo.z_base = f.z_base;
      lo.dir = temp_dir("panel-" + std::to_string(k + 1));
      lo.read_stdin = false;
      lo.static_page = false;
      lo.name = "panel " + std::to_string(k + 1);
      sessions.push_back(std::make_unique<LiveSession>(e, lo, fake_png, LayerEstimator(f.po.sampler, f.po.est),
                                                       ParadoxOptions{}));
    }
    lesson = std::make_unique<PanelLesson>(std::move(sessions), po);
  }
};

nlohmann::json state_of(httplib::Client& c) {
  auto r = c.Get("/api/state");
  return r && r->status == 200 ? nlohmann::json::parse(r->body) : nlohmann::json();
}

// Polls the state until pred holds (or 60 s have passed); returns the last state seen.
template <class Pred>
nlohmann::json wait_for_state(httplib::Client& c, Pred pred) {
  nlohmann::json s;
  for (int k = 0; k < 600; ++k) {
    s = state_of(c);
    if (s.is_object() && pred(s)) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return s;
}
}  // namespace

TEST(PanelLesson, PanelLinesNameAPanelOrEveryPanel) {
  int panel = -1;
  std::string rest, err;
  ASSERT_TRUE(split_panel_line("panel 2 set mu 0.8", 3, &panel, &rest, &err));
  EXPECT_EQ(panel, 2);
  EXPECT_EQ(rest, "set mu 0.8");
  ASSERT_TRUE(split_panel_line("set mu 0.8", 3, &panel, &rest, &err));
  EXPECT_EQ(panel, 0);
  EXPECT_EQ(rest, "set mu 0.8");
  for (const char* bad : {"panel 0 pause", "panel 4 set mu 1", "panel x reset", "panel", "panel 2x reset"}) {
    err.clear();
    EXPECT_FALSE(split_panel_line(bad, 3, &panel, &rest, &err)) << bad;
    EXPECT_NE(err.find("panels 1 to 3"), std::string::npos) << bad << ": " << err;
  }
  EXPECT_TRUE(panel_may_take("set mu 0.8"));
  EXPECT_TRUE(panel_may_take("reset"));
  EXPECT_TRUE(panel_may_take("color velocity"));
  for (const char* lesson_wide : {"pause", "resume", "quit", "help"}) EXPECT_FALSE(panel_may_take(lesson_wide)) << lesson_wide;
}

TEST(PanelLesson, ClocksStayTogetherWhenTheTimeStepsDiffer) {
  PanelOptions po;
  po.frame_interval = 0.5;
  po.duration = 9.0;
  po.workers = 2;
  // Panel 2 takes steps 0.63 times as long: a wall-clock or step-count lockstep would let it
  // fall behind by a third of the lesson; the simulated-time lockstep may not.
  Panels p({0.3, 0.5}, po, {1.0, 0.63});
  const double t0 = p.lesson->time();
  const double dt1 = p.lesson->panel(0).engine().model().dt, dt2 = p.lesson->panel(1).engine().model().dt;
  ASSERT_LT(dt2, 0.7 * dt1);
  ASSERT_EQ(p.lesson->run(), 0);
  const double t1 = p.lesson->panel(0).engine().time(), t2 = p.lesson->panel(1).engine().time();
  EXPECT_NEAR(p.lesson->time(), t0 + 9.0, 1e-6);
  EXPECT_NEAR(t1, t0 + 9.0, 2 * dt1);
  EXPECT_NEAR(t2, t0 + 9.0, 2 * dt1);
  EXPECT_LE(std::fabs(t1 - t2), 2 * dt1) << "panel clocks drifted apart: " << t1 << " vs " << t2;
  EXPECT_GT(p.lesson->panel(1).engine().step() - p.lesson->panel(0).engine().step(), 0.3 * 9.0 / dt1)
      << "the panel with the shorter step took more steps";
  // The lesson's last state (panels.json) shows both panels at that time.
  const auto j = read_json(p.dir + "/panels.json");
  ASSERT_EQ(j["panels"].size(), 2u);
  EXPECT_NEAR(j["panels"][0]["t"].get<double>(), j["panels"][1]["t"].get<double>(), 2 * dt1);
}

TEST(PanelServer, PanelsListedACommandForOnePanelChangesOnlyItAndBadPanelsAre4xx) {
  PanelOptions po;
  po.frame_interval = 0.25;
  Panels p({0.3, 0.5}, po);
  PanelLesson& lesson = *p.lesson;
  std::thread flow([&] { lesson.run(); });
  ServeOptions so;
  so.port = 0;
  so.page = "/panels.html";
  LessonServer server(lesson.view(), lesson.pictures(), lesson.inbox(), so);
  server.start();
  struct Stop {
    PanelLesson& lesson;
    std::thread& flow;
    ~Stop() {
      while (!lesson.inbox().push("quit", "test")) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      flow.join();
    }
  } stop{lesson, flow};
  httplib::Client c("127.0.0.1", server.port());

  nlohmann::json s = wait_for_state(c, [](const nlohmann::json& s) { return s["panels"].size() == 2; });
  ASSERT_EQ(s["panels"].size(), 2u) << s.dump();
  EXPECT_DOUBLE_EQ(s["panels"][0]["mu"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(s["panels"][1]["mu"].get<double>(), 0.5);
  EXPECT_EQ(s["panels"][1]["panel"].get<int>(), 2);
  EXPECT_NE(c.Get("/")->body.find("panels.js"), std::string::npos) << "/ is the panels page";

  // One panel's μ: that panel changes, the other keeps its own.
  auto r = c.Post("/api/command?panel=2", "set mu 0.8", "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 202) << r->body;
  s = wait_for_state(c, [](const nlohmann::json& s) { return s["panels"][1]["mu"].get<double>() == 0.8; });
  EXPECT_DOUBLE_EQ(s["panels"][1]["mu"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(s["panels"][0]["mu"].get<double>(), 0.3);
  // Its picture is its own, drawn after the change; the other panel's is not.
  s = wait_for_state(c, [](const nlohmann::json& s) { return s["panels"][1]["version"].get<int>() >= 3; });
  EXPECT_NE(c.Get("/api/frame.png?panel=2")->body.find("mu=0.8"), std::string::npos);
  EXPECT_NE(c.Get("/api/frame.png?panel=1")->body.find("mu=0.3"), std::string::npos);
  EXPECT_NE(c.Get("/api/frame.png")->body.find("mu=0.3"), std::string::npos) << "no panel: the first";
  // Without a panel, every panel.
  EXPECT_EQ(c.Post("/api/command", "set theta 27", "text/plain")->status, 202);
  s = wait_for_state(c, [](const nlohmann::json& s) {
    return s["panels"][0]["theta_deg"].get<double>() == 27 && s["panels"][1]["theta_deg"].get<double>() == 27;
  });
  EXPECT_DOUBLE_EQ(s["panels"][0]["theta_deg"].get<double>(), 27.0);
  EXPECT_DOUBLE_EQ(s["panels"][1]["mu"].get<double>(), 0.8);
  // The panels' clocks in the state agree.
  EXPECT_NEAR(s["panels"][0]["t"].get<double>(), s["panels"][1]["t"].get<double>(),
              2 * lesson.panel(0).engine().model().dt);

  // Bad panels: a 4xx with a message naming the panels there are; nothing reaches the flow.
  for (const char* q : {"?panel=3", "?panel=0", "?panel=-1"}) {
    r = c.Post(std::string("/api/command") + q, "set mu 1", "text/plain");
    ASSERT_TRUE(r) << q;
    EXPECT_EQ(r->status, 404) << q;
    EXPECT_NE(nlohmann::json::parse(r->body)["error"].get<std::string>().find("panels 1 to 2"), std::string::npos) << q;
    EXPECT_EQ(c.Get(std::string("/api/frame.png") + q)->status, 404) << q;
  }
  for (const char* q : {"?panel=x", "?panel=", "?panel=1.5"}) {
    EXPECT_EQ(c.Post(std::string("/api/command") + q, "set mu 1", "text/plain")->status, 400) << q;
    EXPECT_EQ(c.Get(std::string("/api/frame.png") + q)->status, 400) << q;
  }
  r = c.Post("/api/command?panel=1", "pause", "text/plain");
  EXPECT_EQ(r->status, 400);
  EXPECT_NE(nlohmann::json::parse(r->body)["error"].get<std::string>().find("every panel"), std::string::npos);
  s = state_of(c);
  EXPECT_FALSE(s["paused"].get<bool>());
  EXPECT_DOUBLE_EQ(s["panels"][0]["mu"].get<double>(), 0.3) << "no bad command reached a panel";
  EXPECT_DOUBLE_EQ(s["panels"][1]["mu"].get<double>(), 0.8);
  // Pause is the lesson's: every panel stops, at one time.
  EXPECT_EQ(c.Post("/api/command", "pause", "text/plain")->status, 202);
  s = wait_for_state(c, [](const nlohmann::json& s) { return s["paused"].get<bool>(); });
  EXPECT_TRUE(s["panels"][0]["paused"].get<bool>());
  EXPECT_TRUE(s["panels"][1]["paused"].get<bool>());
}
