// θ_stop by bisection (studies/sweep/sweep_bisect.hpp): on a synthetic oracle (a flow runs above
// θ_stop, arrests below) the bracket is found in the expected number of runs, contains θ_stop
// and is no wider than asked; the edge cases (θ_stop outside the range, an undecided run) end it
// with the right status; every run after the first starts from the lowest angle seen flowing.
// Then the fit of tan θ_stop(H) recovers the parameters of synthetic data.
#include <gtest/gtest.h>

#include <cmath>

#include "studies/sweep/sweep_bisect.hpp"
#include "studies/sweep/theta_stop_fit.hpp"

using namespace chute;

namespace {

struct OracleRun {
  std::vector<double> angles, warm_from;
  Bisection b;
};

OracleRun bisect_with(double theta_stop, double from, double to, double width) {
  OracleRun r{{}, {}, Bisection(from, to, width)};
  for (int guard = 0; guard < 100; ++guard) {
    const auto a = r.b.next();
    if (!a) break;
    r.angles.push_back(*a);
    r.warm_from.push_back(r.b.warm_start() ? *r.b.warm_start() : NAN);
    r.b.record(*a, *a > theta_stop ? Outcome::Flowing : Outcome::Arrested);
  }
  return r;
}

}  // namespace

TEST(Bisection, FindsTheBracketInTheExpectedNumberOfRuns) {
  // From 30° to 16° at 0.5°: 14/2^5 = 0.44 <= 0.5, so 1 run at 30° and 5 halvings.
  for (double ts : {16.7, 18.1, 21.3, 22.0001, 24.6, 29.2}) {
    const OracleRun r = bisect_with(ts, 30.0, 16.0, 0.5);
    EXPECT_EQ(r.b.status(), "bracketed") << ts;
    EXPECT_EQ(r.b.runs(), 6) << ts;
    EXPECT_LE(r.b.lo(), ts);
    EXPECT_GT(r.b.hi(), ts);
    EXPECT_LE(r.b.hi() - r.b.lo(), 0.5);
    EXPECT_EQ(r.angles.front(), 30.0);
    EXPECT_TRUE(std::isnan(r.warm_from.front()));  // the first run: the normal protocol
    // Every later run starts from the lowest angle seen flowing so far, always above it.
    for (std::size_t k = 1; k < r.angles.size(); ++k) EXPECT_GT(r.warm_from[k], r.angles[k]) << ts << " run " << k;
  }
  // The paper's case worked through: θ_stop = 21.3 → 30 F, 23 F, 19.5 A, 21.25 A, 22.125 F, 21.6875 F.
  const OracleRun r = bisect_with(21.3, 30.0, 16.0, 0.5);
  EXPECT_EQ(r.angles, (std::vector<double>{30, 23, 19.5, 21.25, 22.125, 21.6875}));
  EXPECT_EQ(r.warm_from[4], 23.0);
  EXPECT_EQ(r.warm_from[5], 22.125);
}

TEST(Bisection, ClosesOrGivesUpAtTheEdgesOfTheRange) {
  // θ_stop just above the lowest angle: the halvings never see an arrest, so 16° is run last (7 runs).
  OracleRun r = bisect_with(16.2, 30.0, 16.0, 0.5);
  EXPECT_EQ(r.b.status(), "bracketed");
  EXPECT_EQ(r.b.runs(), 7);
  EXPECT_EQ(r.angles.back(), 16.0);
  // Below the range: the lowest angle flows too.
  r = bisect_with(15.0, 30.0, 16.0, 0.5);
  EXPECT_EQ(r.b.status(), "below the range");
  EXPECT_EQ(r.b.runs(), 7);
  // Above the range: the steepest angle arrests, one run.
  r = bisect_with(31.0, 30.0, 16.0, 0.5);
  EXPECT_EQ(r.b.status(), "above the range");
  EXPECT_EQ(r.b.runs(), 1);
  // A run that neither arrests nor is confirmed flowing ends the bracket there, honestly.
  Bisection b(30.0, 16.0, 0.5);
  b.record(*b.next(), Outcome::Flowing);
  b.record(*b.next(), Outcome::Undecided);
  EXPECT_EQ(b.status(), "undecided at 23");
  EXPECT_FALSE(b.next());
  // Finer brackets cost one run per halving: 0.125° needs 7 halvings of 14°.
  EXPECT_EQ(bisect_with(21.3, 30.0, 16.0, 0.125).b.runs(), 1 + 7);
}

TEST(ThetaStopFit, RecoversTheParametersOfSyntheticData) {
  const double t1 = 20.0, t2 = 32.0, a = 8.0;
  auto truth = [&](double h) {
    const double d = M_PI / 180;
    return std::atan(std::tan(t1 * d) + (std::tan(t2 * d) - std::tan(t1 * d)) / (1 + h / a)) / d;
  };
  std::vector<ThetaStopPoint> pts;
  const double off[] = {0.1, -0.12, 0.05, -0.08, 0.11, -0.04, 0.02};  // a scatter within the brackets
  const double hs[] = {5, 10, 15, 20, 30, 40, 50};
  for (int i = 0; i < 7; ++i) pts.push_back({hs[i], truth(hs[i]) + off[i], 0.5 / std::sqrt(12.0)});
  const ThetaStopFit f = fit_theta_stop(pts);
  ASSERT_TRUE(f.ok) << f.error;
  EXPECT_NEAR(f.theta1, t1, 3 * f.theta1_err + 1e-9);
  EXPECT_NEAR(f.theta2, t2, 3 * f.theta2_err + 1e-9);
  EXPECT_NEAR(f.a, a, 3 * f.a_err + 1e-9);
  EXPECT_LT(f.theta1_err, 1.0);
  EXPECT_EQ(f.dof, 4);
  EXPECT_NEAR(f.at(20.0), truth(20.0), 0.2);
  // Too few points: no fit, and it says why.
  pts.resize(3);
  EXPECT_FALSE(fit_theta_stop(pts).ok);
}

// ---- end to end: a tiny pile bracketed by `chutelab sweep` with [bisect] ----
#include <map>
#include <sstream>

#include "sweep_test_util.hpp"

namespace {
const std::string kTinyStaged = chute::testing::tiny_poured_chute(R"([profiles]
converge_tol = 0.5
[regime]
arrest_decay_window = 6.0
flow_window = 20.0
flow_tol = 0.3
trend_block = 2.0
[[stage]]
name = "erase"
theta_deg = 40.0
duration = 3.0
[[stage]]
name = "relax"
theta_deg = 24.0
duration = 150.0
until = "decided"
[[stage]]
name = "measure"
theta_deg = 24.0
duration = 0.0
measure = true
until = "measured"
)");

std::map<std::string, std::string> csv_row(const std::string& text, std::size_t k) {
  std::istringstream in(text);
  std::string head, line;
  std::getline(in, head);
  for (std::size_t i = 0; i <= k; ++i) std::getline(in, line);
  auto split = [](const std::string& l) {
    std::vector<std::string> c(1);
    bool q = false;
    for (char ch : l) {
      if (ch == '"') q = !q;
      else if (ch == ',' && !q) c.emplace_back();
      else c.back() += ch;
    }
    return c;
  };
  const auto h = split(head), v = split(line);
  std::map<std::string, std::string> r;
  for (std::size_t i = 0; i < h.size() && i < v.size(); ++i) r[h[i]] = v[i];
  return r;
}

// The tiny pile's phase-diagram sweep: heights (a TOML list) and the bracket's width.
std::string bisect_sweep(const std::filesystem::path& cache, const std::string& heights, const std::string& width) {
  return std::string(R"(name = "pd"
base = "tiny.toml"
figure = "phase_diagram"
[fidelity]
preset = "preview"
k_n = 5.6e3
n_c = 20
lx = 6.0
ly = 6.0
erase_duration = 3.0
relax_duration = 150.0
measure_duration = 0.0
[set]
"base.cache_dir" = ")") + cache.string() + R"("
[[vary]]
key = "box.h"
values = )" + heights + R"(
[bisect]
keys = ["flow.theta_deg", "stage[1].theta_deg", "stage[2].theta_deg"]
from = 34.0
to = 10.0
width = )" + width + "\n";
}

}  // namespace

TEST(BisectSweep, TinyPileIsBracketedAndResumes) {
  using namespace chute::sweep_test;
  Tmp t;
  write(t.dir / "tiny.toml", kTinyStaged);
  write(t.dir / "sweep.toml", bisect_sweep(t.dir / "cache", "[3.0]", "6.0"));
  const std::string cmd = chutelab() + " sweep " + (t.dir / "sweep.toml").string() + " -j 1 --out " +
                          (t.dir / "out").string();
  std::string log;
  ASSERT_EQ(sh(cmd, &log), 0) << log;
  const auto ts = csv_row(read(t.dir / "out" / "theta_stop.csv"), 0);
  EXPECT_EQ(ts.at("status"), "bracketed") << read(t.dir / "out" / "theta_stop.csv") << log;
  const double lo = std::stod(ts.at("theta_arrested_max")), hi = std::stod(ts.at("theta_flowing_min"));
  EXPECT_LE(hi - lo, 6.0);
  EXPECT_GT(hi, lo);
  // 24° wide at 6°: the run at 34°, two halvings, and the lowest angle if never seen arrested.
  const int runs = std::stoi(ts.at("runs"));
  EXPECT_GE(runs, 3);
  EXPECT_LE(runs, 4);
  // Every run is decided, and every run after the first starts from a flowing one above it.
  const std::string table = read(t.dir / "out" / "table.csv");
  for (int k = 0; k < runs; ++k) {
    const auto r = csv_row(table, std::size_t(k));
    EXPECT_TRUE(r.at("flow") == "flowing" || r.at("flow") == "arrested") << r.at("point") << ": " << r.at("flow");
    if (k == 0) {
      EXPECT_EQ(r.at("point"), "H3_theta34");
      continue;
    }
    const std::string from = r.at("starts_from");
    EXPECT_EQ(from.rfind("H3_theta", 0), 0u) << r.at("point");
    EXPECT_GT(std::stod(from.substr(8)), std::stod(r.at("point").substr(8)));  // from a steeper angle
  }
  EXPECT_TRUE(fs::exists(t.dir / "out" / "theta_stop_fit.json"));  // one height: no fit, and it says why
  EXPECT_NE(read(t.dir / "out" / "theta_stop_fit.json").find("needs at least 4"), std::string::npos);
  // Rerun: every verdict is read back, nothing runs again.
  const auto stamp = fs::last_write_time(t.dir / "out" / "H3_theta34" / "summary.json");
  ASSERT_EQ(sh(cmd, &log), 0) << log;
  EXPECT_EQ(log.find("start H3"), std::string::npos) << log;
  EXPECT_EQ(fs::last_write_time(t.dir / "out" / "H3_theta34" / "summary.json"), stamp);
  EXPECT_EQ(csv_row(read(t.dir / "out" / "theta_stop.csv"), 0), ts);
}

// A resumed sweep keeps the sweep file's order: a unit whose first runs are finished reads
// them back and starts its first unfinished run before a later unit starts its first run
// (with one job at a time; the units are ordered costliest first in the paper's Fig. 2).
TEST(BisectSweep, ResumedUnitStartsItsNextRunBeforeLaterUnits) {
  using namespace chute::sweep_test;
  Tmp t;
  write(t.dir / "tiny.toml", kTinyStaged);
  auto sweep = [&](const std::string& heights, const std::string& width) {
    return bisect_sweep(t.dir / "cache", heights, width);
  };
  const std::string out = (t.dir / "out").string();
  // First invocation: H = 3 only, a coarse bracket (its first runs).
  write(t.dir / "coarse.toml", sweep("[3.0]", "12.0"));
  std::string log;
  ASSERT_EQ(sh(chutelab() + " sweep " + (t.dir / "coarse.toml").string() + " -J 1 --out " + out, &log), 0) << log;
  const int coarse_runs = std::stoi(csv_row(read(t.dir / "out" / "theta_stop.csv"), 0).at("runs"));
  // Second: a finer bracket for H = 3, and a second height after it.
  write(t.dir / "fine.toml", sweep("[3.0, 2.0]", "6.0"));
  ASSERT_EQ(sh(chutelab() + " sweep " + (t.dir / "fine.toml").string() + " -J 1 --out " + out, &log), 0) << log;
  const auto first_start = log.find("start H");
  ASSERT_NE(first_start, std::string::npos) << log;
  EXPECT_EQ(log.compare(first_start, 8, "start H3"), 0) << "H = 2 started before H = 3's next run:\n" << log;
  EXPECT_GT(std::stoi(csv_row(read(t.dir / "out" / "theta_stop.csv"), 0).at("runs")), coarse_runs);
  EXPECT_EQ(csv_row(read(t.dir / "out" / "theta_stop.csv"), 1).at("status"), "bracketed");
}
