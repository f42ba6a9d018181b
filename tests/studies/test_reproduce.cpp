// `chutelab reproduce` end to end on a tiny figure: the dry run prices it and writes nothing; the
// run makes the sweep folder and DIR/reproduction.md with the figure, its runs' regimes, its cost
// and the statement table; a rerun reuses every run; a bad --figures value is refused (exit 2).
#include <gtest/gtest.h>

#include "sweep_test_util.hpp"

using namespace chute::sweep_test;

namespace {

// Figs. 8-9 in miniature: the tiny chute, a μ chain of three from 0.5 outward, adaptive stopping
// with test-sized windows (the chains of fig08-10_mu.toml, at a few time units).
std::string tiny_mu_sweep(const fs::path& dir) {
  return std::string(R"(name = "fig08-09-mu"
base = "tiny.toml"
figure = "mu_effect"
)") + kTinyFidelity + "[set]\n\"base.cache_dir\" = \"" + (dir / "cache").string() + R"("
[[vary]]
key = "flow.theta_deg"
values = [27.5]
[[vary]]
key = "contact.mu"
values = [0.3, 0.5, 0.7]
chain = true
start = 0.5
)";
}

}  // namespace

TEST(Reproduce, TinyFigureEndToEnd) {
  Tmp t;
  const fs::path sweeps = t.dir / "sweeps";
  fs::create_directories(sweeps);
  write(sweeps / "tiny.toml", kTinyScene);
  write(sweeps / "fig08-09_mu.toml", tiny_mu_sweep(t.dir));
  const std::string cmd = chutelab() + " reproduce --sweeps " + sweeps.string() + " --figures 8-9 --out " +
                          (t.dir / "out").string();
  std::string log;
  ASSERT_EQ(sh(cmd + " --dry-run", &log), 0) << log;
  EXPECT_NE(log.find("8-9"), std::string::npos) << log;
  EXPECT_NE(log.find("of CPU"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(t.dir / "out"));  // a dry run writes nothing

  ASSERT_EQ(sh(cmd + " -J 1", &log), 0) << log;
  const fs::path table = t.dir / "out" / "fig08-09-mu" / "table.csv";
  ASSERT_TRUE(fs::exists(table)) << log;
  const std::string md = read(t.dir / "out" / "reproduction.md");
  EXPECT_NE(md.find("## Figs. 8–9"), std::string::npos) << md;
  EXPECT_NE(md.find("3 runs:"), std::string::npos) << md;
  EXPECT_NE(md.find("of CPU"), std::string::npos) << md;
  EXPECT_NE(md.find("Fidelity: preview (adjusted)"), std::string::npos) << md;
  if (sh("command -v python3") == 0) {  // the statement table, from scripts/reproduction_check.py
    EXPECT_NE(md.find("| fig. | the paper says |"), std::string::npos) << md;
    EXPECT_NE(md.find("| 9b | χ decreases monotonically with μ |"), std::string::npos) << md;
  }
  // Resumable: a rerun finds every run finished.
  const auto stamp = fs::last_write_time(t.dir / "out" / "fig08-09-mu" / "theta27.5_mu0.5" / "summary.json");
  ASSERT_EQ(sh(cmd, &log), 0) << log;
  EXPECT_EQ(fs::last_write_time(t.dir / "out" / "fig08-09-mu" / "theta27.5_mu0.5" / "summary.json"), stamp);
  // Bad input: named, exit code 2, nothing run.
  EXPECT_EQ(sh(chutelab() + " reproduce --sweeps " + sweeps.string() + " --figures 11 --out " + (t.dir / "bad").string(), &log), 2);
  EXPECT_NE(log.find("--figures: value \"11\" is not a figure"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(t.dir / "bad"));
}
