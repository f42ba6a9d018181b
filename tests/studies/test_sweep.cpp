// Sweeps end to end through the binary: four tiny runs locally and under mpirun giving the same
// table, resume skipping finished runs, failing points reported while the others finish, an
// interrupted sweep, and exit code 2 for bad sweep files.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "studies/sweep/sweep_plots.hpp"
#include "studies/sweep/sweep_table.hpp"
#include "studies/sweep/sweep_mpi.hpp"
#include "sweep_test_util.hpp"

using namespace chute;
using namespace chute::sweep_test;

namespace {


// The same rows, the run's cost aside (wall time differs from one run to the next).
bool same_results(const std::vector<std::map<std::string, std::string>>& a,
                  const std::vector<std::map<std::string, std::string>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (without_cost(a[i]) != without_cost(b[i])) return false;
  return true;
}

std::string tiny_sweep(const std::string& vary) {
  return std::string("name = \"tiny\"\nbase = \"tiny.toml\"\nfigure = \"mu_effect\"\n") + kTinyFidelity + vary;
}

const char* kFourPoints = R"(
[[vary]]
key = "flow.theta_deg"
values = [20.0, 28.0]
[[vary]]
key = "contact.mu"
values = [0.3, 0.5]
)";


}  // namespace

TEST(SweepRun, LocalAndMpiGiveTheSameTableResumeSkipsFinishedRuns) {
  Tmp t;
  write(t.dir / "tiny.toml", kTinyScene);
  // The base cache lives in the test's folder.
  write(t.dir / "sweep.toml", tiny_sweep(std::string("[set]\n\"base.cache_dir\" = \"") + (t.dir / "cache").string() +
                                         "\"\n" + kFourPoints));
  std::string log;
  const std::string sweep = chutelab() + " sweep " + (t.dir / "sweep.toml").string();
  ASSERT_EQ(sh(sweep + " --dry-run --out " + (t.dir / "local").string(), &log), 0) << log;
  EXPECT_NE(log.find("4 point(s)"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(t.dir / "local"));  // a dry run writes nothing

  ASSERT_EQ(sh(sweep + " -J 2 -j 1 --out " + (t.dir / "local").string(), &log), 0) << log;
  const auto local = read_csv_rows(t.dir / "local" / "table.csv");
  ASSERT_EQ(local.size(), 4u) << read(t.dir / "local" / "table.csv");
  const char* names[] = {"theta20_mu0.3", "theta20_mu0.5", "theta28_mu0.3", "theta28_mu0.5"};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(local[i].at("point"), names[i]);
    EXPECT_EQ(local[i].at("status"), "ok") << local[i].at("error");
    EXPECT_EQ(local[i].at("N_flowing"), "108");
    EXPECT_EQ(local[i].at("threads"), "1");
    EXPECT_NEAR(std::stod(local[i].at("time")), 3.0, 0.01);
    EXPECT_NE(local[i].at("fidelity").find("preview (adjusted)"), std::string::npos);
    const auto sum = nlohmann::json::parse(read(t.dir / "local" / names[i] / "summary.json"));
    EXPECT_EQ(local[i].at("final_kinetic_energy"), sum["final_kinetic_energy"].dump());
  }
  EXPECT_EQ(local[0].at("flow.theta_deg"), "20");
  EXPECT_EQ(local[1].at("contact.mu"), "0.5");
  EXPECT_EQ(local[1].at("mu"), "0.5");
  EXPECT_NE(local[0].at("final_kinetic_energy"), local[1].at("final_kinetic_energy"));  // μ matters
  EXPECT_TRUE(fs::exists(t.dir / "local" / "zeta.csv"));
  if (chute::sweep_plots_available()) {  // the mu-effect figure's panels, issue 10's included
    EXPECT_TRUE(fs::exists(t.dir / "local" / "plots" / "zeta_over_max.png"));
    EXPECT_TRUE(fs::exists(t.dir / "local" / "plots" / "dissipation_vs_mu.png"));
  }
  const auto fig = nlohmann::json::parse(read(t.dir / "local" / "figure.json"));
  EXPECT_EQ(fig["runs"].size(), 4u);
  EXPECT_NE(fig["title"].get<std::string>().find("fidelity preview"), std::string::npos);

  // Rerun: everything finished is skipped; a run whose summary is gone runs again.
  const auto stamp = fs::last_write_time(t.dir / "local" / names[0] / "summary.json");
  ASSERT_EQ(sh(sweep + " -J 2 -j 1 --out " + (t.dir / "local").string(), &log), 0) << log;
  EXPECT_NE(log.find("0 to run, 4 finished before"), std::string::npos) << log;
  EXPECT_EQ(fs::last_write_time(t.dir / "local" / names[0] / "summary.json"), stamp);
  fs::remove(t.dir / "local" / names[2] / "summary.json");
  ASSERT_EQ(sh(sweep + " -J 2 -j 1 --out " + (t.dir / "local").string(), &log), 0) << log;
  EXPECT_NE(log.find("1 to run, 3 finished before"), std::string::npos) << log;
  EXPECT_NE(log.find("theta28_mu0.3: ok"), std::string::npos) << log;
  EXPECT_TRUE(same_results(read_csv_rows(t.dir / "local" / "table.csv"), local));  // the same run again

  // The same sweep over two MPI ranks: the same rows (runs are deterministic at one thread).
  if (!mpi_built() || sh("command -v mpirun") != 0)
    GTEST_SKIP() << "built without MPI or no mpirun: the MPI half is not tested";
  ASSERT_EQ(sh("mpirun -n 2 --oversubscribe --allow-run-as-root " + sweep + " -j 1 --out " +
                   (t.dir / "mpi").string(), &log), 0) << log;
  EXPECT_NE(log.find("2 MPI ranks"), std::string::npos) << log;
  EXPECT_NE(log.find("rank 1"), std::string::npos) << log;  // the second rank took runs
  // Rank 0 finding nothing to run lets the other ranks go (no hang).
  write(t.dir / "bad.toml", "base = \"tiny.toml\"\n[[vary]]\nkey = \"contact.mu\"\nvalues = [-1.0]\n");
  EXPECT_NE(sh("timeout 60 mpirun -n 2 --oversubscribe --allow-run-as-root " + chutelab() + " sweep " +
                   (t.dir / "bad.toml").string() + " --out " + (t.dir / "bad").string(), &log), 124) << log;
  EXPECT_NE(log.find("no point has a valid scene"), std::string::npos) << log;
  const auto mpi = read_csv_rows(t.dir / "mpi" / "table.csv");
  ASSERT_EQ(mpi.size(), local.size());
  for (std::size_t i = 0; i < local.size(); ++i) {
    ASSERT_EQ(mpi[i].size(), local[i].size());
    for (auto& [col, v] : local[i]) {
      if (col != "wall_s" && col != "cpu_s" && col != "particle_steps_per_s") {
        EXPECT_EQ(mpi[i].at(col), v) << names[i] << " " << col;
      }
    }
  }
}

TEST(SweepRun, FailingPointsAreReportedAndTheOthersFinish) {
  Tmp t;
  write(t.dir / "tiny.toml", kTinyScene);
  // e_n = 2 is refused by the scene (invalid, never runs); a missing initial state fails the run.
  write(t.dir / "sweep.toml", tiny_sweep(std::string("[set]\n\"base.cache_dir\" = \"") + (t.dir / "cache").string() + R"("
[[vary]]
key = "contact.e_n"
values = [0.88, 2.0]
[[vary]]
key = "initial_state"
values = ["", "missing.h5"]
labels = ["new", "missing"]
name = "init"
)"));
  std::string log;
  const std::string sweep = chutelab() + " sweep " + (t.dir / "sweep.toml").string() + " -j 1 --out " +
                            (t.dir / "out").string();
  EXPECT_EQ(sh(sweep + " --dry-run", &log), 2) << log;  // validation: a point is invalid
  EXPECT_NE(log.find("en2_initnew"), std::string::npos) << log;
  EXPECT_EQ(sh(sweep + " --jobs 2", &log), 1) << log;
  EXPECT_NE(log.find("error: point en2_initnew: contact.e_n: value 2.0 is out of range"), std::string::npos) << log;
  const auto rows = read_csv_rows(t.dir / "out" / "table.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].at("point"), "en0.88_initnew");
  EXPECT_EQ(rows[0].at("status"), "ok");
  EXPECT_NE(rows[0].at("final_kinetic_energy"), "");
  EXPECT_EQ(rows[1].at("status"), "failed");
  EXPECT_NE(rows[1].at("error").find("exit code 2: initial_state"), std::string::npos) << rows[1].at("error");
  EXPECT_EQ(rows[2].at("status"), "invalid");
  EXPECT_NE(rows[2].at("error").find("contact.e_n"), std::string::npos);
  EXPECT_EQ(rows[2].at("final_kinetic_energy"), "");
  EXPECT_EQ(rows[3].at("status"), "invalid");
  EXPECT_FALSE(fs::exists(t.dir / "out" / "en2_initnew"));
}

TEST(SweepRun, AnInterruptedSweepStopsItsRunsAndSaysSo) {
  Tmp t;
  write(t.dir / "tiny.toml", kTinyScene);
  // Far too long to finish (300 tau took ~10 s a run before the engine got faster; at
  // 30,000 tau no run ends before the interrupt).
  std::string sw = tiny_sweep(std::string("[set]\n\"base.cache_dir\" = \"") + (t.dir / "cache").string() + "\"\n" +
                              "[[vary]]\nkey = \"contact.mu\"\nvalues = [0.3, 0.5]\n");
  sw.replace(sw.find("relax_duration = 1.0"), 20, "relax_duration = 30000.0");
  write(t.dir / "sweep.toml", sw);
  const std::string out = (t.dir / "out").string(), log = (t.dir / "log.txt").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string file = (t.dir / "sweep.toml").string();
    ::freopen(log.c_str(), "w", stdout);
    ::execl(test_paths::binary, "chutelab", "sweep", file.c_str(), "--jobs", "2", "--threads", "1", "--out",
            out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  for (int i = 0; i < 1500 && !(fs::exists(t.dir / "out" / "mu0.3" / "run.log") && fs::exists(t.dir / "out" / "mu0.5" / "run.log")); ++i)
    ::usleep(20000);
  ::usleep(1500000);  // into the stages
  ::kill(pid, SIGINT);
  int st = 0;
  ASSERT_EQ(::waitpid(pid, &st, 0), pid);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 3) << read(log);
  const auto rows = read_csv_rows(t.dir / "out" / "table.csv");
  ASSERT_EQ(rows.size(), 2u) << read(log);
  for (auto& r : rows) EXPECT_EQ(r.at("status"), "interrupted") << r.at("point") << ": " << r.at("error");
  EXPECT_NE(read(log).find("2 interrupted"), std::string::npos) << read(log);
}

TEST(SweepRun, SweepFileErrorsExitWithCodeTwo) {
  Tmp t;
  write(t.dir / "tiny.toml", kTinyScene);
  std::string log;
  write(t.dir / "a.toml", "base = \"tiny.toml\"\nfigur = \"profiles\"\n");
  EXPECT_EQ(sh(chutelab() + " sweep " + (t.dir / "a.toml").string() + " --dry-run", &log), 2);
  EXPECT_NE(log.find("figur: unknown sweep key (did you mean 'figure'?)"), std::string::npos) << log;
  write(t.dir / "b.toml", "base = \"tiny.toml\"\n[[vary]]\nkey = \"contact.muu\"\nvalues = [0.2]\n");
  EXPECT_EQ(sh(chutelab() + " sweep " + (t.dir / "b.toml").string() + " --out " + (t.dir / "o").string(), &log), 2);
  EXPECT_NE(log.find("did you mean 'contact.mu'"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(t.dir / "o"));  // nothing written
  write(t.dir / "c.toml", "base = \"tiny.toml\"\n[[vary]]\nkey = \"contact.mu\"\nvalues = [-1.0, -2.0]\n");
  EXPECT_EQ(sh(chutelab() + " sweep " + (t.dir / "c.toml").string() + " --out " + (t.dir / "o").string(), &log), 2);
  EXPECT_NE(log.find("no point has a valid scene"), std::string::npos) << log;
  EXPECT_EQ(sh(chutelab() + " sweep " + (t.dir / "nothere.toml").string(), &log), 2);
  write(t.dir / "d.toml", "base = \"tiny.toml\"\n");
  EXPECT_EQ(sh(chutelab() + " sweep " + (t.dir / "d.toml").string() + " --dry-run", &log), 0) << log;
  EXPECT_EQ(sh(chutelab() + " sweep " + (t.dir / "d.toml").string() + " --fidelity papr", &log), 2);
  EXPECT_NE(log.find("did you mean \"paper\""), std::string::npos) << log;
}

// What `settled` says of an adaptive run, from its summary: the relaxation's end, and, where it
// reached its longest duration, whether the measuring window passed the trend test.
TEST(SweepTable, SettledStateOfAdaptiveRuns) {
  auto summary = [](const std::string& relax_end, const char* measured) {
    nlohmann::json s = {{"stopping",
                         {{"relax", {{"until", "relaxed"}, {"ended_by", relax_end}}},
                          {"measure", {{"until", "measured"}, {"ended_by", "converged"}}}}}};
    if (measured) s["trend_measured"] = {{"steady", std::string(measured) == "steady"}};
    return s;
  };
  EXPECT_EQ(settled_state(summary("relaxed", nullptr)), "relaxed");
  EXPECT_EQ(settled_state(summary("duration", nullptr)), "not_relaxed");
  EXPECT_EQ(settled_state(summary("duration", "rising")), "not_relaxed");
  EXPECT_EQ(settled_state(summary("duration", "steady")), "steady_measured");
  EXPECT_EQ(flow_state(summary("duration", "steady")), "flowing");
  EXPECT_EQ(flow_state(summary("duration", "rising")), "undecided");
  EXPECT_EQ(settled_state(summary("arrested", nullptr)), "arrested");
  EXPECT_EQ(settled_state(nlohmann::json{{"steps", 10}}), "");  // not an adaptive run
  // What the figures draw hollow (render/run_plots.cpp): only the runs never steady.
  EXPECT_TRUE(never_steady(summary("duration", "rising")));
  EXPECT_FALSE(never_steady(summary("duration", "steady")));
  EXPECT_FALSE(never_steady(summary("relaxed", nullptr)));
}
