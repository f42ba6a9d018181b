// Continuation chains (app/sweep_chain.hpp): the order of a chain, each point warm-started from
// the right point's final state without its erase stage, resume in the middle of a chain, a
// failed point ending its chain while the rest goes on, and mpirun giving the same table.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>

#include "studies/sweep/sweep_chain.hpp"
#include "studies/sweep/sweep_mpi.hpp"
#include "io/scene_error.hpp"
#include "sweep_test_util.hpp"

using namespace chute;
using namespace chute::sweep_test;

namespace {

nlohmann::json summary_of(const fs::path& dir) { return nlohmann::json::parse(read(dir / "summary.json")); }

// The point names of each chain, in run order.
std::vector<std::vector<std::string>> chain_names(const SweepSpec& s) {
  std::vector<std::vector<std::string>> out;
  for (auto& c : s.chains) {
    out.emplace_back();
    for (auto p : c) out.back().push_back(s.points[p].name);
  }
  return out;
}

std::string parent_name(const SweepSpec& s, const std::string& point) {
  for (auto& p : s.points)
    if (p.name == point) return p.parent < 0 ? "" : s.points[std::size_t(p.parent)].name;
  return "?";
}

const char* kChainSweep = R"(
[[vary]]
key = "contact.mu"
values = [0.3, 0.5]
[[vary]]
key = "flow.theta_deg"
values = [26.0, 30.0, 28.0]
chain = true
)";

std::string chain_sweep(const fs::path& dir, const std::string& vary) {
  return std::string("name = \"chain\"\nbase = \"tiny.toml\"\nfigure = \"none\"\n") + kTinyFidelity +
         "[set]\n\"base.cache_dir\" = \"" + (dir / "cache").string() + "\"\n" + vary;
}

// table.csv rows by point name (no quoted commas here but the fidelity's, which is the same in every row).
std::map<std::string, std::map<std::string, std::string>> table_by_point(const fs::path& p) {
  std::map<std::string, std::map<std::string, std::string>> rows;
  for (const auto& r : read_csv_rows(p)) rows[r.at("point")] = without_cost(r);
  return rows;
}

}  // namespace

TEST(SweepChain, OrderFromTheLargestValueDownOrOutwardFromTheStart) {
  const ChainOrder down = chain_order({26.0, 30.0, 28.0}, -1);
  EXPECT_EQ(down.order, (std::vector<std::size_t>{1, 2, 0}));  // 30, 28, 26
  EXPECT_EQ(down.parent, (std::vector<long>{-1, 1, 2}));
  const ChainOrder out = chain_order({0.1, 0.2, 0.3, 0.5, 0.7, 1.0}, 3);  // start at 0.5
  EXPECT_EQ(out.order, (std::vector<std::size_t>{3, 2, 1, 0, 4, 5}));    // 0.5, 0.3, 0.2, 0.1, 0.7, 1.0
  EXPECT_EQ(out.parent, (std::vector<long>{-1, 3, 2, 1, 3, 4}));         // 0.7 starts from 0.5, not 0.1
}

TEST(SweepChain, TheFileDeclaresChainsAndTheOtherAxesMakeIndependentOnes) {
  Tmp t;
  write(t.dir / "tiny.toml", kTinyScene);
  const SweepSpec s = SweepSpec::from_string(chain_sweep(t.dir, kChainSweep), t.dir.string(), "chain");
  ASSERT_EQ(s.chains.size(), 2u);
  EXPECT_EQ(chain_names(s)[0], (std::vector<std::string>{"mu0.3_theta30", "mu0.3_theta28", "mu0.3_theta26"}));
  EXPECT_EQ(chain_names(s)[1], (std::vector<std::string>{"mu0.5_theta30", "mu0.5_theta28", "mu0.5_theta26"}));
  EXPECT_EQ(parent_name(s, "mu0.3_theta26"), "mu0.3_theta28");
  EXPECT_EQ(parent_name(s, "mu0.5_theta30"), "");
  // Without a chain axis every point is a chain of its own.
  const SweepSpec plain = SweepSpec::from_string(
      chain_sweep(t.dir, "[[vary]]\nkey = \"contact.mu\"\nvalues = [0.3, 0.5]\n"), t.dir.string(), "plain");
  EXPECT_EQ(plain.chains.size(), 2u);
  // Bad chains are refused with the key named.
  auto refused = [&](const std::string& vary, const std::string& key) {
    try {
      SweepSpec::from_string(chain_sweep(t.dir, vary), t.dir.string(), "bad");
      ADD_FAILURE() << "accepted: " << vary;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  refused("[[vary]]\nkey = \"contact.mu\"\nvalues = [0.3, 0.5]\nchain = true\nstart = 0.4\n", "vary[0].start");
  refused("[[vary]]\nkey = \"contact.mu\"\nvalues = [0.3, 0.5]\nstart = 0.3\n", "vary[0].start");
  refused("[[vary]]\nkey = \"contact.mu\"\nvalues = [0.3, 0.5]\nchain = 1\n", "vary[0].chain");
  refused("[[vary]]\nkey = \"contact.damping\"\nvalues = [\"restitution\", \"constant\"]\nchain = true\n",
          "vary[0].chain");
  // A zip may repeat a value in one key (validation.toml: μ = 0.5 at two angles), not a whole step.
  refused("[[vary]]\nzip = { \"contact.mu\" = [0.3, 0.3], \"contact.e_n\" = [0.8, 0.8] }\nlabels = [\"a\", \"b\"]\n",
          "vary[0].zip");
  EXPECT_EQ(SweepSpec::from_string(chain_sweep(t.dir, "[[vary]]\nzip = { \"contact.mu\" = [0.3, 0.3], \"contact.e_n\" = "
                                                      "[0.8, 0.9] }\nlabels = [\"a\", \"b\"]\n"),
                                   t.dir.string(), "zip").points.size(), 2u);
  refused(std::string(kChainSweep) + "[[vary]]\nkey = \"contact.e_n\"\nvalues = [0.5, 0.88]\nchain = true\n",
          "vary[2].chain");
}

TEST(SweepChain, WarmStartsFromTheRightPointResumesMidChainAndMpiAgrees) {
  Tmp t;
  write(t.dir / "tiny.toml", kTinyScene);
  write(t.dir / "sweep.toml", chain_sweep(t.dir, kChainSweep));
  const fs::path out = t.dir / "local";
  const std::string sweep = chutelab() + " sweep " + (t.dir / "sweep.toml").string() + " -j 1";
  std::string log;
  ASSERT_EQ(sh(sweep + " --jobs 2 --out " + out.string(), &log), 0) << log;
  auto rows = table_by_point(out / "table.csv");
  ASSERT_EQ(rows.size(), 6u);
  for (auto& [name, r] : rows) EXPECT_EQ(r.at("status"), "ok") << name << ": " << r.at("error");
  EXPECT_EQ(rows["mu0.3_theta28"].at("starts_from"), "mu0.3_theta30");
  EXPECT_EQ(rows["mu0.5_theta26"].at("starts_from"), "mu0.5_theta28");
  EXPECT_EQ(rows["mu0.5_theta30"].at("starts_from"), "");
  // The first point runs the whole protocol (erase 1 + relax 1 + measure 1); each next point
  // continues its parent's final state (same clock) without the erase stage: 2 more time units.
  for (const char* mu : {"mu0.3", "mu0.5"}) {
    const double t30 = summary_of(out / (std::string(mu) + "_theta30"))["time"].get<double>();
    const double t28 = summary_of(out / (std::string(mu) + "_theta28"))["time"].get<double>();
    const double t26 = summary_of(out / (std::string(mu) + "_theta26"))["time"].get<double>();
    EXPECT_NEAR(t30, 3.0, 0.01);
    EXPECT_NEAR(t28, t30 + 2.0, 0.01);  // whole steps: each stage 0.9997
    EXPECT_NEAR(t26, t28 + 2.0, 0.01);
    const std::string scene = read(out / (std::string(mu) + "_theta26") / "scene.toml");
    EXPECT_NE(scene.find((out / (std::string(mu) + "_theta28") / "final_state.h5").string()), std::string::npos);
  }
  // Different μ chains are different flows.
  EXPECT_NE(rows["mu0.3_theta26"].at("final_kinetic_energy"), rows["mu0.5_theta26"].at("final_kinetic_energy"));

  // Resume in the middle of a chain: the last point of one chain never ran, the middle one was
  // interrupted (its summary says so). Both run again, the middle one first; the rest is skipped.
  const auto first = rows;
  fs::remove_all(out / "mu0.3_theta26");
  {
    auto s = summary_of(out / "mu0.3_theta28");
    s["interrupted"] = true;
    write(out / "mu0.3_theta28" / "summary.json", s.dump());
  }
  // A finished run written by a binary that had one scene key less (here: trend_z, at its
  // default) is the same scene, not a changed one: it is skipped.
  {
    std::istringstream in(read(out / "mu0.5_theta30" / "scene.toml"));
    std::string line, text;
    bool dropped = false;
    while (std::getline(in, line)) {
      if (line.rfind("trend_z", 0) == 0) {
        dropped = true;
        continue;
      }
      text += line + "\n";
    }
    ASSERT_TRUE(dropped);
    write(out / "mu0.5_theta30" / "scene.toml", text);
  }
  ASSERT_EQ(sh(sweep + " --jobs 2 --out " + out.string(), &log), 0) << log;
  EXPECT_NE(log.find("2 to run, 4 finished before"), std::string::npos) << log;
  EXPECT_LT(log.find("start mu0.3_theta28"), log.find("start mu0.3_theta26")) << log;
  EXPECT_EQ(table_by_point(out / "table.csv"), first);  // the same bits again

  // Under mpirun a chain is one unit of work: the same table.
  if (!mpi_built() || sh("command -v mpirun") != 0) GTEST_SKIP() << "built without MPI or no mpirun";
  ASSERT_EQ(sh("mpirun -n 2 --oversubscribe --allow-run-as-root " + sweep + " --out " + (t.dir / "mpi").string(), &log), 0)
      << log;
  auto mpi = table_by_point(t.dir / "mpi" / "table.csv");
  auto local = first;
  // A warm start's base_source names the state file in its own sweep folder; the rest is the same.
  for (auto* rs : {&mpi, &local})
    for (auto& [name, r] : *rs) r.erase("base_source");
  EXPECT_EQ(mpi, local);
}

TEST(SweepChain, AFailedPointEndsItsChainAndTheOtherBranchGoesOn) {
  Tmp t;
  write(t.dir / "tiny.toml", kTinyScene);
  // A zip chain is ordered by its first key by name (contact.e_n): outward from e_n = 0.88,
  // 0.88, 0.8 (down), then 0.9, 0.95 (up). The 0.9 point is invalid (its μ = -1 is out of range),
  // so 0.95, which would start from it, does not run; 0.8 does.
  write(t.dir / "sweep.toml", chain_sweep(t.dir, "[[vary]]\nzip = { \"contact.mu\" = [0.3, 0.5, -1.0, 0.9], "
                                                  "\"contact.e_n\" = [0.8, 0.88, 0.9, 0.95] }\n"
                                                  "labels = [\"a\", \"b\", \"c\", \"d\"]\nname = \"p\"\n"
                                                  "chain = true\nstart = 0.88\n"));
  std::string log;
  EXPECT_EQ(sh(chutelab() + " sweep " + (t.dir / "sweep.toml").string() + " -j 1 --out " +
                   (t.dir / "out").string(), &log), 1) << log;
  auto rows = table_by_point(t.dir / "out" / "table.csv");
  EXPECT_EQ(rows["pb"].at("status"), "ok");
  EXPECT_EQ(rows["pa"].at("status"), "ok");
  EXPECT_EQ(rows["pa"].at("starts_from"), "pb");
  EXPECT_EQ(rows["pc"].at("status"), "invalid");
  EXPECT_EQ(rows["pc"].at("starts_from"), "pb");
  EXPECT_EQ(rows["pd"].at("status"), "not_run");
  EXPECT_NE(rows["pd"].at("error").find("its chain ended at pc (invalid)"), std::string::npos) << rows["pd"].at("error");
  EXPECT_FALSE(fs::exists(t.dir / "out" / "pd"));
}

// Outward from a start, the branch above depends on the start point alone: with two jobs it runs
// beside the branch below once the start has ended (both branches' first points start before
// either ends); with one job the order is the chain's (start, below, above).
TEST(SweepChain, TheBranchAboveTheStartRunsBesideTheBranchBelow) {
  Tmp t;
  write(t.dir / "tiny.toml", kTinyScene);
  const std::string vary =
      "[[vary]]\nzip = { \"contact.mu\" = [0.3, 0.5, 0.7, 0.9], \"contact.e_n\" = [0.8, 0.88, 0.9, 0.95] }\n"
      "labels = [\"a\", \"b\", \"c\", \"d\"]\nname = \"p\"\nchain = true\nstart = 0.88\n";
  write(t.dir / "sweep.toml", chain_sweep(t.dir, vary));
  const SweepSpec s = SweepSpec::from_file((t.dir / "sweep.toml").string());
  ASSERT_EQ(s.chains.size(), 1u);
  EXPECT_EQ(chain_names(s)[0], (std::vector<std::string>{"pb", "pa", "pc", "pd"}));
  ASSERT_EQ(s.chain_forks.size(), 1u);
  EXPECT_EQ(s.chain_forks[0], 2u);  // pc, the first point above the start
  auto line_of = [](const std::string& log, const std::string& what) {
    const auto at = log.find(what);
    return at == std::string::npos ? std::string::npos : std::size_t(std::count(log.begin(), log.begin() + long(at), '\n'));
  };
  std::string log;
  ASSERT_EQ(sh(chutelab() + " sweep " + (t.dir / "sweep.toml").string() + " -J 2 -j 1 --out " +
                   (t.dir / "two").string(), &log), 0) << log;
  const std::size_t start_a = line_of(log, "start pa"), start_c = line_of(log, "start pc");
  const std::size_t end_b = line_of(log, " pb: ok"), end_a = line_of(log, " pa: ok"), end_c = line_of(log, " pc: ok");
  ASSERT_NE(end_a, std::string::npos) << log;
  ASSERT_NE(end_c, std::string::npos) << log;
  EXPECT_GT(start_a, end_b) << log;
  EXPECT_GT(start_c, end_b) << log;
  EXPECT_LT(std::max(start_a, start_c), std::min(end_a, end_c)) << log;
  auto rows = table_by_point(t.dir / "two" / "table.csv");
  EXPECT_EQ(rows["pc"].at("starts_from"), "pb");
  EXPECT_EQ(rows["pd"].at("starts_from"), "pc");
  // One job: the chain's own order, and the same final states as with two (same parents).
  ASSERT_EQ(sh(chutelab() + " sweep " + (t.dir / "sweep.toml").string() + " -J 1 -j 1 --out " +
                   (t.dir / "one").string(), &log), 0) << log;
  EXPECT_LT(line_of(log, " pa: ok"), line_of(log, "start pc")) << log;
  for (const char* p : {"pa", "pb", "pc", "pd"})
    EXPECT_EQ(read(t.dir / "one" / p / "final_state.h5").size(), read(t.dir / "two" / p / "final_state.h5").size()) << p;
  EXPECT_EQ(summary_of(t.dir / "one" / "pd")["averages"], summary_of(t.dir / "two" / "pd")["averages"]);
}
