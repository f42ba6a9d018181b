// The speed–accuracy study: deviations and their noise on constructed runs with known answers,
// the plan of a study (ladders, warm start), the table built from run folders, and a tiny study
// end to end through the binary.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "studies/tradeoff/tradeoff_plan.hpp"
#include "studies/tradeoff/tradeoff_table.hpp"
#include "io/h5file.hpp"
#include "io/profile_files.hpp"
#include "measure/deviation.hpp"
#include "measure_fixtures.hpp"
#include "sweep_test_util.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;

nlohmann::json summary(double phi, double phi_err, double vx, double vx_err, double a, std::nullptr_t a_err) {
  return {{"averages", {{"phi", phi}, {"vx", vx}, {"T", 0.2}, {"Zc", 2.0}, {"chi", 0.25}, {"zeta", 0.5}}},
          {"averages_err", {{"phi", phi_err}, {"vx", vx_err}, {"T", 0.01}, {"Zc", 0.0}, {"chi", nullptr}, {"zeta", 0.01}}},
          {"bagnold", {{"A", a}, {"A_err", a_err}}}};
}

const Deviation& find(const std::vector<Deviation>& ds, const std::string& name) {
  for (auto& d : ds)
    if (d.observable == name) return d;
  throw std::runtime_error("no deviation " + name);
}

TEST(Deviation, DepthAveragesAgainstTheReferenceWithCombinedErrors) {
  const std::vector<std::pair<std::string, nlohmann::json>> runs = {
      {"ref", summary(0.58, 0.004, 3.0, 0.1, 0.2, nullptr)}, {"run", summary(0.60, 0.003, 3.1, 0.2, 0.15, nullptr)}};
  const RunTable t = build_run_table(runs);
  const auto ds = average_deviations(t, 1, 0);
  ASSERT_EQ(ds.size(), 7u);
  const Deviation& phi = find(ds, "phi");
  EXPECT_NEAR(phi.dev, 0.02 / 0.58, 1e-12);
  EXPECT_NEAR(phi.sigma, 0.005 / 0.58, 1e-12);  // sqrt(0.003² + 0.004²) = 0.005
  EXPECT_EQ(phi.significant(), 1);               // 3.4 % against 2 x 0.86 %
  const Deviation& vx = find(ds, "vx");
  EXPECT_NEAR(vx.dev, 0.1 / 3.0, 1e-12);
  EXPECT_NEAR(vx.sigma, std::sqrt(0.05) / 3.0, 1e-12);
  EXPECT_EQ(vx.significant(), 0);  // 3.3 % is within 2 x 7.5 % of noise
  EXPECT_NEAR(find(ds, "T").dev, 0.0, 1e-15);
  EXPECT_EQ(find(ds, "T").significant(), 0);
  EXPECT_EQ(find(ds, "Zc").significant(), 0);  // zero errors and equal values: not significant
  EXPECT_EQ(find(ds, "chi").significant(), -1);  // an unknown error: undecided
  EXPECT_NEAR(find(ds, "bagnold_A").dev, -0.25, 1e-12);
  EXPECT_EQ(find(ds, "bagnold_A").significant(), -1);
}

RunProfiles profiles(double z0, std::size_t n, double bulk_value, double outside, double err) {
  RunProfiles p;
  for (std::size_t i = 0; i < n; ++i) p.z.push_back(z0 + 0.25 * double(i));
  for (const char* name : {"phi", "vx"}) {
    auto& v = p.value[name];
    auto& e = p.error[name];
    for (double z : p.z) {
      v.push_back(z >= 1.0 && z <= 3.0 ? bulk_value * (name[0] == 'v' ? z : 1.0) : outside);
      e.push_back(err);
    }
  }
  return p;
}

TEST(Deviation, ProfileL2OverTheBulkWithItsNoiseLevel) {
  const RunProfiles ref = profiles(0.125, 20, 1.0, 5.0, 0.04);
  // The run's grid starts one bin higher: bins are matched by their centre.
  const RunProfiles run = profiles(0.375, 19, 1.08, -7.0, 0.03);
  const Deviation phi = profile_deviation("phi", run, ref, 1.0, 3.0);
  EXPECT_EQ(phi.bins, 8);                    // centres 1.125 ... 2.875
  EXPECT_NEAR(phi.dev, 0.08, 1e-12);         // 8 % everywhere in the bulk; outside ignored
  EXPECT_NEAR(phi.sigma, 0.05, 1e-12);       // sqrt(8 (0.03² + 0.04²)) / sqrt(8)
  EXPECT_EQ(phi.significant(), 0);           // 0.08 is not above 2 x 0.05
  const Deviation vx = profile_deviation("vx", run, ref, 1.0, 3.0);
  EXPECT_NEAR(vx.dev, 0.08, 1e-12);          // a profile scaled by 1.08 is 8 % away in L2
  double s2 = 0;
  for (double z = 1.125; z < 3.0; z += 0.25) s2 += z * z;
  EXPECT_NEAR(vx.sigma, std::sqrt(8 * 0.0025 / s2), 1e-12);
  EXPECT_EQ(vx.significant(), 1);
  // A NaN bin is left out; a profile the run lacks is undefined.
  RunProfiles gap = run;
  gap.value["phi"][4] = NAN;  // z = 1.375
  EXPECT_EQ(profile_deviation("phi", gap, ref, 1.0, 3.0).bins, 7);
  EXPECT_TRUE(std::isnan(profile_deviation("T", run, ref, 1.0, 3.0).dev));
}

void write_profiles(const std::string& dir, double scale) {
  fs::create_directories(dir);
  H5File f = H5File::create(dir + "/profiles.h5");
  f.group("/profiles");
  f.group("/derived");
  std::vector<double> z, phi, err;
  for (int i = 0; i < 12; ++i) {
    z.push_back(0.125 + 0.25 * i);
    phi.push_back(i >= 4 && i < 8 ? 0.6 * scale : 0.3);
    err.push_back(0.001);
  }
  f.write("/profiles/z", z);
  f.write("/profiles/phi", phi);
  f.write("/profiles/phi_err", err);
  f.write("/derived/z_bulk_lo", std::vector<double>{1.0});
  f.write("/derived/z_bulk_hi", std::vector<double>{2.0});
}

TEST(Deviation, ReadsProfilesFromTheRunFileAndRefusesMissingOnes) {
  const std::string dir = testing::temp_dir("deviation-h5");
  write_profiles(dir + "/a", 1.0);
  const RunProfiles p = read_run_profiles(dir + "/a/profiles.h5");
  ASSERT_EQ(p.z.size(), 12u);
  EXPECT_DOUBLE_EQ(p.value.at("phi")[5], 0.6);
  EXPECT_DOUBLE_EQ(p.error.at("phi")[5], 0.001);
  EXPECT_DOUBLE_EQ(p.z_bulk_lo, 1.0);
  EXPECT_DOUBLE_EQ(p.z_bulk_hi, 2.0);
  EXPECT_EQ(p.value.count("vx"), 0u);
  EXPECT_THROW(read_run_profiles(dir + "/none/profiles.h5"), RunTableError);
  fs::remove_all(dir);
}

std::string tiny_scene(const std::string& dir) {
  return testing::write_scene(dir, "tiny", testing::tiny_chute(3.0, R"(
[flow]
theta_deg = 28.0
[protocol]
erase_duration = 1.0
relax_duration = 1.0
measure_duration = 2.0
[profiles]
wait_steady = false
)"));
}

TEST(TradeoffPlan, OneAxisAtATimeFromTheReferenceWithWarmStart) {
  const std::string dir = testing::temp_dir("tradeoff-plan");
  const std::string scene = tiny_scene(dir);
  TradeoffOptions o;
  o.k_n = {5.6e3, 5.6e2};
  o.n_c = {25, 10, 25};  // a repeat of the reference is skipped
  o.box = {1.0, 0.5};
  o.t_avg = {1.0, 0.25};
  TradeoffPlan p = plan_tradeoff(scene, o, dir + "/out", true);
  ASSERT_EQ(p.points.size(), 5u);
  EXPECT_EQ(p.points[0].name, "reference");
  EXPECT_EQ(p.points[1].name, "kn_k0-10000");
  EXPECT_EQ(p.points[2].name, "nc_10");
  EXPECT_EQ(p.points[3].name, "box_0.5");
  EXPECT_EQ(p.points[4].name, "tavg_0.25");
  EXPECT_NEAR(p.points[3].lx, 6.0 * std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(p.points[4].t_avg, 0.5);
  EXPECT_DOUBLE_EQ(p.points[1].n_c, 25);
  EXPECT_TRUE(p.prepare.points.empty());
  const auto& sets = p.ladder.points[2].sets;
  EXPECT_NE(std::find(sets.begin(), sets.end(), "time.n_c=10"), sets.end());
  EXPECT_NE(std::find(sets.begin(), sets.end(), "contact.k_n=5600"), sets.end());
  EXPECT_NE(std::find(sets.begin(), sets.end(), "protocol.measure_duration=2"), sets.end());

  o.prepare = 30;
  o.relax = 0.5;
  p = plan_tradeoff(scene, o, dir + "/out", true);
  ASSERT_EQ(p.prepare.points.size(), 2u);  // one per box size
  EXPECT_EQ(p.points[3].prepare, 1);
  EXPECT_EQ(p.points[4].prepare, 0);
  const auto& ps = p.prepare.points[0].sets;
  EXPECT_NE(std::find(ps.begin(), ps.end(), "protocol.relax_duration=30"), ps.end());
  EXPECT_NE(std::find(ps.begin(), ps.end(), "protocol.measure_duration=0"), ps.end());
  const auto& ls = p.ladder.points[4].sets;
  EXPECT_NE(std::find(ls.begin(), ls.end(), "protocol.erase_duration=0"), ls.end());
  EXPECT_NE(std::find(ls.begin(), ls.end(), "protocol.relax_duration=0.5"), ls.end());
  const std::string init = "initial_state=\"" + fs::absolute(dir + "/out/" + p.prepare.points[0].name + "/final_state.h5").lexically_normal().string() + "\"";
  EXPECT_NE(std::find(ls.begin(), ls.end(), init), ls.end());

  // A fixed γ_n would change e_n with k_n: refused.
  const std::string fixed = testing::write_scene(
      dir, "fixed", "[box]\nlx = 6.0\nly = 6.0\nh = 3.0\n[contact]\nk_n = 5.6e3\ndamping = \"per_mass\"\ngamma_n = 50.0\n");
  EXPECT_THROW(plan_tradeoff(fixed, TradeoffOptions{}, dir, true), SceneError);
  o.axes = {"k_n", "stiffness"};
  EXPECT_THROW(plan_tradeoff(scene, o, dir, true), SceneError);
  o.axes = {"k_n"};
  o.n_c = {};
  EXPECT_THROW(plan_tradeoff(scene, o, dir, true), SceneError);
  fs::remove_all(dir);
}

TEST(TradeoffTable, DeviationsFromConstructedRunFolders) {
  const std::string dir = testing::temp_dir("tradeoff-table");
  TradeoffPlan plan;
  plan.points.resize(2);
  plan.points[0].name = "reference";
  plan.points[1].name = "kn_k0-10";
  plan.points[1].axis = "k_n";
  plan.points[1].lx = 6.0 * std::sqrt(0.5);  // (a box fraction's side: no short decimal form)
  plan.points[1].k_n = 2e5 / 3;
  std::vector<PointResult> results(2);
  results[0].status = results[1].status = "ok";
  results[0].summary = summary(0.58, 0.004, 3.0, 0.1, 0.2, nullptr);
  results[1].summary = summary(0.60, 0.003, 3.1, 0.2, 0.15, nullptr);
  results[1].summary["wall_s"] = 2.0;
  results[1].summary["threads"] = 1;
  results[1].summary["cpu_s"] = 1.5;
  results[1].summary["particle_steps_per_s"] = 75000.0;
  results[1].summary["N_flowing"] = 100;
  results[1].summary["N_base"] = 50;
  results[1].summary["health"] = {{"overlap_mean", 0.004}, {"overlap_max", 0.03}, {"overlap_rule_ok", true}};
  write_profiles(dir + "/reference", 1.0);
  write_profiles(dir + "/kn_k0-10", 1.05);
  const auto rows = tradeoff_rows(plan, results, dir);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows[0].averages.empty());
  EXPECT_NEAR(find(rows[1].averages, "phi").dev, 0.02 / 0.58, 1e-12);
  const Deviation& prof = find(rows[1].profiles, "phi");
  EXPECT_EQ(prof.bins, 4);  // bulk [1, 2]: centres 1.125 ... 1.875
  EXPECT_NEAR(prof.dev, 0.05, 1e-12);
  EXPECT_NEAR(prof.sigma, std::sqrt(2 * 1e-6) / 0.6, 1e-12);
  const SweepTable t = tradeoff_table(rows);
  EXPECT_EQ(t.cell(1, "phi_significant"), "1");
  EXPECT_EQ(t.cell(1, "vx_significant"), "0");
  EXPECT_EQ(std::stod(t.cell(1, "profile_phi_l2")), prof.dev);  // 0.05 to round-off, every digit kept
  EXPECT_EQ(t.cell(1, "cpu_s"), "1.5");
  EXPECT_EQ(t.cell(1, "particle_steps"), "150000");
  EXPECT_EQ(t.cell(1, "particle_steps_per_cpu_s"), "100000");
  EXPECT_EQ(t.cell(1, "overlap_rule_ok"), "1");
  EXPECT_EQ(t.cell(0, "phi"), "0.58");
  // The csv: every number in its shortest form that reads back to the same double.
  for (const char* c : {"lx", "k_n", "phi_dev", "phi_sigma", "profile_phi_sigma"})
    EXPECT_GT(t.cell(1, c).size(), 10u) << c << " = " << t.cell(1, c);  // more than %.6g's digits
  EXPECT_EQ(std::stod(t.cell(1, "lx")), plan.points[1].lx);
  EXPECT_EQ(std::stod(t.cell(1, "k_n")), plan.points[1].k_n);
  EXPECT_EQ(std::stod(t.cell(1, "phi_dev")), find(rows[1].averages, "phi").dev);
  EXPECT_EQ(std::stod(t.cell(1, "phi_sigma")), find(rows[1].averages, "phi").sigma);
  EXPECT_EQ(std::stod(t.cell(1, "profile_phi_sigma")), prof.sigma);
  EXPECT_EQ(t.cell(1, "wall_s"), "2");
  EXPECT_EQ(t.cell(1, "threads"), "1");
  // The printed table: each deviation to two digits of its σ.
  const std::string text = tradeoff_text(rows);
  EXPECT_NE(text.find("+3.45*"), std::string::npos) << text;  // φ: 3.45 % ± 0.86 %, significant
  EXPECT_NE(text.find("+3.3 "), std::string::npos) << text;   // V_x: 3.3 % ± 7.5 %, within the noise
  EXPECT_EQ(text.find("+3.33"), std::string::npos) << text;
  // Without a finished reference there is nothing to compare.
  results[0].status = "failed";
  EXPECT_EQ(tradeoff_rows(plan, results, dir)[1].note, "the reference run did not finish");
  fs::remove_all(dir);
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(Health, RunPrintsEnergyResidualAndOverlaps) {
  const std::string dir = testing::temp_dir("health-print");
  const std::string scene = tiny_scene(dir);
  const std::string cmd = "OMP_WAIT_POLICY=passive " + std::string(test_paths::binary) + " run " + scene + " --out " + dir +
                          "/run --threads 1 --set protocol.measure_duration=0 > " + dir + "/log.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string log = read_text(dir + "/log.txt");
  const auto s = testing::read_json(dir + "/run/summary.json");
  char expect[64];
  std::snprintf(expect, sizeof expect, "energy balance residual %.2e", s["health"]["energy_residual"].get<double>());
  EXPECT_NE(log.find(expect), std::string::npos) << log;
  std::snprintf(expect, sizeof expect, "overlaps mean %.2e d", s["health"]["overlap_mean"].get<double>());
  EXPECT_NE(log.find(expect), std::string::npos) << log;
  EXPECT_NE(log.find("rule of thumb: mean below 0.01 d holds"), std::string::npos) << log;
  fs::remove_all(dir);
}


TEST(TradeoffRun, TinyStudyEndToEndAndResumed) {
  const std::string dir = testing::temp_dir("tradeoff-run");
  const std::string scene = tiny_scene(dir);
  const std::string cmd = "OMP_WAIT_POLICY=passive " + std::string(test_paths::binary) + " tradeoff " + scene + " --out " + dir +
                          "/study --axes k_n,n_c,t_avg --k-n 5.6e3,2.8e3 --n-c 25,12 --t-avg 1,0.5 --prepare 2 --relax 0.5 --jobs 2";
  ASSERT_EQ(std::system((cmd + " > " + dir + "/log.txt 2>&1").c_str()), 0);
  const auto rows = sweep_test::read_csv_rows(dir + "/study/tradeoff.csv");
  ASSERT_EQ(rows.size(), 4u);
  const auto ref = testing::read_json(dir + "/study/reference/summary.json");
  const auto kn = testing::read_json(dir + "/study/kn_k0-2000/summary.json");
  EXPECT_EQ(rows[0].at("point"), "reference");
  EXPECT_EQ(rows[1].at("point"), "kn_k0-2000");
  EXPECT_EQ(rows[2].at("point"), "nc_12");
  EXPECT_EQ(rows[3].at("point"), "tavg_0.5");
  for (auto& r : rows) EXPECT_EQ(r.at("status"), "ok") << r.at("point") << ": " << r.at("note");
  // Warm start: every fidelity started from the prepared flow, without an erase stage.
  EXPECT_EQ(ref["base_source"].get<std::string>(),
            fs::absolute(dir + "/study/prepare_6x6/final_state.h5").lexically_normal().string());
  for (auto& st : ref["stages"]) EXPECT_NE(st["name"].get<std::string>(), "erase");
  EXPECT_DOUBLE_EQ(ref["stages"][0]["duration"].get<double>(), 0.5);  // --relax
  EXPECT_NEAR(ref["k_n"].get<double>(), 5.6e3, 1e-9);
  EXPECT_NEAR(kn["k_n"].get<double>(), 2.8e3, 1e-9);
  const double phi = ref["averages"]["phi"], phi_kn = kn["averages"]["phi"];
  EXPECT_NEAR(std::stod(rows[1].at("phi_dev")), (phi_kn - phi) / phi, 1e-5 * std::abs(phi));
  EXPECT_NEAR(std::stod(rows[0].at("overlap_mean")), ref["health"]["overlap_mean"].get<double>(), 1e-6);
  EXPECT_GT(ref["cpu_s"].get<double>(), 0.0);
  EXPECT_LE(ref["cpu_s"].get<double>(), 1.05 * ref["wall_s"].get<double>() + 0.01);  // one thread
  EXPECT_FALSE(rows[2].at("profile_vx_l2").empty());
  EXPECT_GT(std::stod(rows[2].at("profile_vx_l2")), 0.0);
  // Half the averaging time: the reference's window cut in two (same start, shorter).
  const auto half = testing::read_json(dir + "/study/tavg_0.5/summary.json");
  EXPECT_NEAR(half["averaging_window"]["t_start"].get<double>(), ref["averaging_window"]["t_start"].get<double>(), 1e-9);
  EXPECT_TRUE(fs::exists(dir + "/study/tradeoff.json"));
  // Rerun: every run is found finished and reused; the table is the same.
  const std::string first = read_text(dir + "/study/tradeoff.csv");
  ASSERT_EQ(std::system((cmd + " > " + dir + "/log2.txt 2>&1").c_str()), 0);
  EXPECT_EQ(read_text(dir + "/log2.txt").find("start "), std::string::npos);
  EXPECT_EQ(read_text(dir + "/study/tradeoff.csv"), first);
  // A longer preparation makes new initial states: the fidelities started from the old ones rerun.
  std::string longer = cmd;
  longer.replace(longer.find("--prepare 2"), 11, "--prepare 3");
  ASSERT_EQ(std::system((longer + " > " + dir + "/log3.txt 2>&1").c_str()), 0);
  const std::string log3 = read_text(dir + "/log3.txt");
  EXPECT_NE(log3.find("start prepare_6x6"), std::string::npos) << log3;
  EXPECT_NE(log3.find("start reference: its preparation run ran again"), std::string::npos) << log3;
  // Bad options: exit code 2, nothing run.
  EXPECT_EQ(testing::run_chutelab("tradeoff " + scene + " --axes k_n,speed --out " + dir + "/bad"), 2);
  EXPECT_FALSE(fs::exists(dir + "/bad"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace chute
