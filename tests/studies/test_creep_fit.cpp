// scripts/creep_fit.py on synthetic time series: a second, slow relaxation is told from a creep
// that goes on, its time constant and plateau recovered; a straight rise shows no curvature.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <regex>
#include <sstream>

#include "sweep_test_util.hpp"
#include "test_paths.hpp"

namespace {
using namespace chute::sweep_test;

// A run folder's timeseries.csv: 20 τ of erase, then V_x(t) sampled every 0.5 τ with 1 % noise.
void series(const fs::path& dir, const std::function<double(double)>& vx) {
  fs::create_directories(dir);
  std::ostringstream s;
  s << "t,stage,ke,vx_mean\n";
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (double t = 0.5; t <= 1600.0; t += 0.5)
    s << t << "," << (t < 20 ? "erase" : "relax") << ",1.0," << vx(t) * (1.0 + noise(rng)) << "\n";
  write(dir / "timeseries.csv", s.str());
}

// The table row of `point`: its cells.
std::vector<std::string> row(const std::string& table, const std::string& point) {
  std::istringstream in(table);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("| " + point + " |", 0) == 0) {
      std::vector<std::string> cells;
      std::string c;
      std::istringstream l(line.substr(1));
      while (std::getline(l, c, '|')) cells.push_back(c);
      return cells;
    }
  return {};
}

}  // namespace

TEST(CreepFit, TellsASlowRelaxationFromACreepThatGoesOn) {
  if (sh("command -v python3") != 0) GTEST_SKIP() << "no python3";
  Tmp t;
  series(t.dir / "sweep" / "ends", [](double x) { return 7.5 - 0.4 * std::exp(-x / 250.0) - 1.5 * std::exp(-x / 60.0); });
  series(t.dir / "sweep" / "goes_on", [](double x) { return 7.0 * (1.0 + 3e-5 * x); });
  std::string out;
  ASSERT_EQ(sh("python3 " + std::string(test_paths::source_dir) + "/scripts/creep_fit.py " + (t.dir / "sweep").string(), &out), 0)
      << out;
  const auto ends = row(out, "ends"), goes = row(out, "goes_on");
  ASSERT_GE(ends.size(), 7u) << out;
  ASSERT_GE(goes.size(), 7u) << out;
  const double tau2 = std::stod(ends[4]);
  EXPECT_GT(tau2, 200.0) << out;
  EXPECT_LT(tau2, 310.0) << out;
  EXPECT_NEAR(std::stod(ends[5]), 7.5, 0.04) << out;  // the plateau, not the last block's value
  EXPECT_NE(goes[4].find("no curvature"), std::string::npos) << out;
  // The line's slope, % per 1,000 τ: 3 %, relative to the last block (7.32).
  EXPECT_NEAR(std::stod(goes[3]), 2.1e-4 / 7.32 * 1e5, 0.4) << out;
  // A folder with no time series: named, exit status not 0.
  fs::create_directories(t.dir / "empty");
  EXPECT_NE(sh("python3 " + std::string(test_paths::source_dir) + "/scripts/creep_fit.py " + (t.dir / "empty").string() + " 2>&1", &out), 0);
  EXPECT_NE(out.find("no timeseries.csv"), std::string::npos) << out;
}
