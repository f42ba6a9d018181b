// Sweep files and tables: expansion of a sweep file into points (products, ranges, zips, linked
// keys, fidelity), its strict errors, the ready paper sweeps, and the combined table and figure
// tables on constructed results.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "studies/sweep/sweep_plan.hpp"
#include "studies/sweep/sweep_spec.hpp"
#include "studies/sweep/sweep_table.hpp"
#include "sweep_test_util.hpp"

using namespace chute;
using namespace chute::sweep_test;

TEST(SweepSpec, ExpandsProductsRangesZipsAndLinkedKeysInOrder) {
  Tmp t;
  write(t.dir / "tiny.toml", kTinyScene);
  const SweepSpec s = SweepSpec::from_string(R"(
base = "tiny.toml"
fidelity = "paper"
[set]
seed = 9
contact.e_n = 0.7
[[vary]]
key = "box.h"
values = [5, 10]
[[vary]]
key = "contact.mu"
range = { from = 0.1, to = 0.5, step = 0.1 }
[[vary]]
zip = { "contact.k_n" = [5.6e4, 5.6e6], "time.n_c" = [25, 50] }
labels = ["soft", "stiff"]
name = ""
)", t.dir.string(), "demo");
  ASSERT_EQ(s.points.size(), 2u * 5u * 2u);
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.points[0].name, "H5_mu0.1_soft");
  EXPECT_EQ(s.points[1].name, "H5_mu0.1_stiff");
  EXPECT_EQ(s.points[2].name, "H5_mu0.2_soft");  // the last axis turns fastest
  EXPECT_EQ(s.points[19].name, "H10_mu0.5_stiff");
  EXPECT_EQ(s.points[4].name, "H5_mu0.3_soft");  // 0.1 + 2 · 0.1, not 0.30000000000000004
  // Order: fidelity (7 fields), then [set], then the point's values, then its name.
  const auto& sets = s.points[1].sets;
  ASSERT_EQ(sets.size(), 7u + 2u + 4u + 1u);
  EXPECT_EQ(sets[0], "contact.k_n=5600000");
  EXPECT_EQ(sets[2], "box.lx=25.3");
  EXPECT_EQ(sets[6], "protocol.measure_duration=400");
  EXPECT_EQ(sets[7], "contact.e_n=0.7");
  EXPECT_EQ(sets[8], "seed=9");
  EXPECT_EQ(sets[9], "box.h=5");
  EXPECT_EQ(sets[10], "contact.mu=0.1");
  EXPECT_EQ(sets[11], "contact.k_n=5600000.0");
  EXPECT_EQ(sets[12], "time.n_c=50");
  EXPECT_EQ(sets[13], "name=\"demo-H5_mu0.1_stiff\"");
  // Varied k_n wins over the fidelity's and the label says so.
  EXPECT_NE(s.fidelity_text().find("k_n varied"), std::string::npos) << s.fidelity_text();
  EXPECT_NE(s.fidelity_text().find("box 25.3 x 20 d"), std::string::npos) << s.fidelity_text();
  // Plot defaults: x the last axis, series the one before.
  EXPECT_EQ(s.plot.x, "contact.k_n");
  EXPECT_EQ(s.plot.series, "contact.mu");

  // Linked keys: one value for the θ of two custom stages; fidelity durations go to the stages
  // of those names.
  write(t.dir / "staged.toml", std::string(kTinyScene) +
                                   "[[stage]]\nname = \"erase\"\ntheta_deg = 40.0\n"
                                   "[[stage]]\nname = \"relax\"\nuntil = \"arrested\"\n"
                                   "[[stage]]\nname = \"measure\"\nmeasure = true\nuntil = \"arrested\"\n");
  const SweepSpec st = SweepSpec::from_string(R"(
base = "staged.toml"
figure = "phase_diagram"
[fidelity]
relax_duration = 7.0
[[vary]]
keys = ["stage[1].theta_deg", "stage[2].theta_deg"]
values = [21.5]
name = "theta"
)", t.dir.string(), "staged");
  ASSERT_EQ(st.points.size(), 1u);
  EXPECT_EQ(st.points[0].name, "theta21.5");
  const auto& ss = st.points[0].sets;
  EXPECT_NE(std::find(ss.begin(), ss.end(), "stage[1].duration=7"), ss.end());
  EXPECT_NE(std::find(ss.begin(), ss.end(), "stage[2].duration=200"), ss.end());  // fast: 200 τ
  EXPECT_NE(std::find(ss.begin(), ss.end(), "stage[0].duration=20"), ss.end());
  EXPECT_NE(std::find(ss.begin(), ss.end(), "stage[2].theta_deg=21.5"), ss.end());
  EXPECT_NE(st.fidelity_text().find("fast (adjusted)"), std::string::npos);
}

TEST(SweepSpec, BadSweepFilesNameTheKeyAndSuggest) {
  Tmp t;
  write(t.dir / "tiny.toml", kTinyScene);
  auto error_of = [&](const std::string& text) -> std::string {
    try {
      SweepSpec::from_string(text, t.dir.string(), "bad");
    } catch (const SceneError& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string b = "base = \"tiny.toml\"\n";
  EXPECT_NE(error_of(b + "figur = \"profiles\"").find("did you mean 'figure'"), std::string::npos);
  EXPECT_NE(error_of(b + "figure = \"profile\"").find("did you mean \"profiles\""), std::string::npos);
  EXPECT_NE(error_of(b + "fidelity = \"papr\"").find("did you mean \"paper\""), std::string::npos);
  EXPECT_NE(error_of(b + "[fidelity]\nk_nn = 3.0").find("did you mean 'fidelity.k_n'"), std::string::npos);
  EXPECT_NE(error_of(b + "[fidelity]\nk_n = -3.0").find("fidelity.k_n: value -3.0 is out of range"), std::string::npos);
  EXPECT_NE(error_of(b + "[set]\ncontact.muu = 0.2").find("set.contact.muu: unknown scene key (did you mean 'contact.mu'"),
            std::string::npos);
  EXPECT_NE(error_of(b + "[[vary]]\nkey = \"contact.mu\"\nvalue = [0.1]").find("did you mean 'vary[0].values'"),
            std::string::npos);
  EXPECT_NE(error_of(b + "[[vary]]\nkey = \"contact.mu\"\nrange = {from = 0.1, to = 0.5, stp = 0.1}")
                .find("vary[0].range.stp: unknown sweep key (did you mean 'vary[0].range.step'"),
            std::string::npos);
  EXPECT_NE(error_of(b + "[[vary]]\nkey = \"contact.mu\"\nrange = {from = 0.5, to = 0.1, step = 0.1}").find("vary[0].range.to"),
            std::string::npos);
  EXPECT_NE(error_of(b + "[[vary]]\nkey = \"contact.mu\"\nrange = {from = 0.1, to = 0.5, step = 0.0}").find("must be positive"),
            std::string::npos);
  EXPECT_NE(error_of(b + "[[vary]]\nkey = \"contact.mu\"\nvalues = []").find("empty list"), std::string::npos);
  EXPECT_NE(error_of(b + "[[vary]]\nkey = \"contact.mu\"\nvalues = [0.1, 0.10]").find("appears twice"), std::string::npos);
  EXPECT_NE(error_of(b + "[[vary]]\nzip = {\"contact.mu\" = [0.1, 0.2], \"contact.e_n\" = [0.5]}").find("same length"),
            std::string::npos);
  EXPECT_NE(error_of(b + "[[vary]]\nkey = \"contact.mu\"\nvalues = [0.1]\n[[vary]]\nkey = \"contact.mu\"\nvalues = [0.2]")
                .find("a second time"),
            std::string::npos);
  EXPECT_NE(error_of(b + "[set]\ncontact.mu = 0.3\n[[vary]]\nkey = \"contact.mu\"\nvalues = [0.2]").find("also varied"),
            std::string::npos);
  EXPECT_NE(error_of(b + "[[vary]]\nkey = \"name\"\nvalues = [\"a b\"]").find("cannot be part of a folder name"),
            std::string::npos);
  EXPECT_NE(error_of(b + "[[vary]]\nkey = \"contact.mu\"\nvalues = [0.1]\n[plot]\nx = \"box.h\"").find("plot.x"),
            std::string::npos);
  EXPECT_NE(error_of(b + "[[vary]]\nkey = \"contact.mu\"\nvalues = [0.1]\n[plot]\nselect = {\"contact.mu\" = 0.4}")
                .find("not one of the values"),
            std::string::npos);
  EXPECT_NE(error_of("figure = \"none\"").find("base: is missing"), std::string::npos);
  EXPECT_NE(error_of("base = \"nope.toml\"").find("does not exist"), std::string::npos);
}

TEST(SweepSpec, ThePaperSweepsAreValidAndDocumented) {
  // Every point of every ready sweep has a valid scene, at each fidelity.
  const fs::path paper = fs::path(test_paths::scenes) / "paper";
  const std::map<std::string, std::size_t> points = {{"phase_diagram.toml", 91}, {"profiles_theta.toml", 5},
                                                     {"profiles_height.toml", 5}, {"profiles_stiffness.toml", 3},
                                                     {"mu_effect.toml", 27}};
  Tmp t;
  for (auto& [file, n] : points)
    for (const char* fid : {"", "paper", "preview"}) {
      const SweepSpec s = SweepSpec::from_file((paper / file).string(), fid);
      EXPECT_EQ(s.points.size(), n) << file;
      for (auto& p : plan_sweep(s, (t.dir / "none").string(), false, 1))
        EXPECT_NE(p.action, PointAction::Invalid) << file << " " << fid << ": " << p.error;
    }
  const SweepSpec mu = SweepSpec::from_file((paper / "mu_effect.toml").string());
  EXPECT_EQ(mu.points[0].name, "theta27.5_mu0.1");
  EXPECT_EQ(mu.plot.select.size(), 1u);
  const SweepSpec kn = SweepSpec::from_file((paper / "profiles_stiffness.toml").string(), "paper");
  EXPECT_NE(kn.points[0].sets.back().find("k0-100"), std::string::npos);
  // docs/sweeps.md lists every key of the sweep file.
  const std::string doc = read(fs::path(test_paths::source_dir) / "docs" / "sweeps.md");
  for (auto& k : sweep_keys()) EXPECT_NE(doc.find("| `" + k.path + "` |"), std::string::npos) << k.path;
}

TEST(SweepSpec, TheReproductionSweepsAreValidAndReduced) {
  // scenes/reproduction made docs/reproduction.md: each point valid, and the fidelity line says
  // it is the adjusted fast preset at n_c = 20 (what the doc states).
  const fs::path dir = fs::path(test_paths::scenes) / "reproduction";
  const std::map<std::string, std::size_t> points = {{"phase_diagram.toml", 28}, {"profiles_theta.toml", 5},
                                                     {"profiles_height.toml", 5}, {"profiles_stiffness.toml", 3},
                                                     {"mu_effect.toml", 9},       {"mu_angles.toml", 5}};
  Tmp t;
  for (auto& [file, n] : points) {
    const SweepSpec s = SweepSpec::from_file((dir / file).string());
    EXPECT_EQ(s.points.size(), n) << file;
    EXPECT_NE(s.fidelity_text().find("n_c 20"), std::string::npos) << file << ": " << s.fidelity_text();
    for (auto& p : plan_sweep(s, (t.dir / "none").string(), false, 1))
      EXPECT_NE(p.action, PointAction::Invalid) << file << ": " << p.error;
  }
}

TEST(SweepTable, GathersWhateverResultsEachRunHas) {
  Tmp t;
  write(t.dir / "tiny.toml", kTinyScene);
  const SweepSpec s = SweepSpec::from_string(R"(
base = "tiny.toml"
figure = "phase_diagram"
[[vary]]
key = "box.h"
values = [10, 20]
[[vary]]
key = "flow.theta_deg"
values = [20, 21, 22, 23]
)", t.dir.string(), "pd");
  std::vector<PointPlan> plans(s.points.size());
  std::vector<PointResult> res(s.points.size());
  // H = 10: arrested at 20, 21 (regime classifier), flowing from 22; H = 20: arrested at 20 by
  // a stage that ended so (no classifier), flowing above; one failed run.
  const double h[] = {10, 10, 10, 10, 20, 20, 20, 20}, th[] = {20, 21, 22, 23, 20, 21, 22, 23};
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    plans[i].params.h = h[i];
    plans[i].params.theta_deg = th[i];
    res[i].status = "ok";
    res[i].summary = {{"N_flowing", 100}, {"final_kinetic_energy", 50.0}, {"wall_s", 2.0}};
  }
  res[0].summary["regime"] = "arrested";
  res[1].summary["regime"] = {{"class", "arrested"}, {"ke_slope", -0.5}};
  res[2].summary["regime"] = "steady";
  res[2].summary["averages"] = {{"phi", 0.58}, {"chi", 0.25}, {"Zc", 2.0}};
  res[2].summary["bagnold"] = {{"A", 1.5}, {"r2", 0.99}};
  res[3].summary["regime"] = "accelerating";
  res[4].summary["stages"] = {{{"name", "relax"}, {"ended_by", "arrested"}}};
  res[5].summary["final_kinetic_energy"] = 1e-4;  // 1e-6 per grain: arrested
  res[6].summary["regime"] = "transient";           // not counted for θ_stop
  res[7].status = "failed";
  res[7].error = "exit code 4: health check";

  const SweepTable tab = build_table(s, plans, res);
  EXPECT_EQ(tab.cell(0, "point"), "H10_theta20");
  EXPECT_EQ(tab.cell(0, "box.h"), "10");
  EXPECT_EQ(tab.cell(2, "flow.theta_deg"), "22");
  EXPECT_EQ(tab.cell(2, "averages.phi"), "0.58");
  EXPECT_EQ(tab.cell(2, "bagnold.A"), "1.5");
  EXPECT_EQ(tab.cell(0, "averages.phi"), "");  // a run without averages: an empty cell
  EXPECT_EQ(tab.cell(1, "regime.class"), "arrested");
  EXPECT_EQ(tab.cell(1, "flow"), "arrested");
  EXPECT_EQ(tab.cell(4, "flow"), "arrested");
  EXPECT_EQ(tab.cell(5, "flow"), "arrested");
  EXPECT_EQ(tab.cell(6, "flow"), "undecided");
  EXPECT_EQ(tab.cell(7, "status"), "failed");
  EXPECT_EQ(tab.cell(7, "error"), "exit code 4: health check");
  EXPECT_EQ(tab.columns.back(), "wall_s");  // the cost last
  EXPECT_LT(tab.column("regime"), tab.column("final_kinetic_energy"));
  EXPECT_NE(tab.cell(3, "fidelity").find("fast: k_n k0/100"), std::string::npos);

  const SweepTable ts = theta_stop_table(s, plans, res);
  ASSERT_EQ(ts.rows.size(), 2u);
  EXPECT_EQ(ts.cell(0, "H"), "10");
  EXPECT_EQ(ts.cell(0, "theta_arrested_max"), "21");
  EXPECT_EQ(ts.cell(0, "theta_flowing_min"), "22");
  EXPECT_EQ(ts.cell(0, "theta_stop"), "21.5");
  EXPECT_EQ(ts.cell(1, "theta_arrested_max"), "21");  // 20, 21 arrested; 22 undecided; 23 failed
  EXPECT_EQ(ts.cell(1, "theta_flowing_min"), "");
  EXPECT_EQ(ts.cell(1, "theta_stop"), "");             // no flowing run: above the range
  EXPECT_EQ(ts.cell(1, "runs"), "2");
}

TEST(SweepTable, ZetaIsNormalisedWithinEachSeries) {
  Tmp t;
  write(t.dir / "tiny.toml", kTinyScene);
  const SweepSpec s = SweepSpec::from_string(R"(
base = "tiny.toml"
figure = "mu_effect"
[[vary]]
key = "flow.theta_deg"
values = [24, 27.5]
[[vary]]
key = "contact.mu"
values = [0.2, 0.5, 0.8]
)", t.dir.string(), "mu");
  std::vector<PointPlan> plans(s.points.size());
  std::vector<PointResult> res(s.points.size());
  const double chi[] = {0.4, 0.3, 0.1, 0.5, 0.3, 0.2}, zc[] = {1.0, 2.0, 2.5, 1.0, 2.0, 1.0};
  for (std::size_t i = 0; i < res.size(); ++i) {
    res[i].status = "ok";
    res[i].summary = {{"averages", {{"chi", chi[i]}, {"Zc", zc[i]}}}};
  }
  res[4].summary["averages"]["zeta"] = 0.66;  // the run's own ζ wins over χ·Z_c
  const SweepTable z = zeta_table(s, plans, res);
  ASSERT_EQ(z.rows.size(), 6u);
  EXPECT_EQ(z.columns[0], "flow.theta_deg");
  EXPECT_EQ(z.columns[1], "contact.mu");
  EXPECT_EQ(z.cell(0, "zeta"), "0.4");
  EXPECT_EQ(z.cell(1, "zeta_over_max"), "1");           // 0.6 is the θ = 24 maximum
  // Shortest round-trip text: the CSV holds the exact double (0.4 / 0.6).
  EXPECT_EQ(z.cell(0, "zeta_over_max"), "0.6666666666666667");
  EXPECT_EQ(std::stod(z.cell(0, "zeta_over_max")), 0.4 / 0.6);
  EXPECT_EQ(z.cell(2, "zeta_over_max"), "0.4166666666666667");  // 0.25 / 0.6
  EXPECT_EQ(z.cell(4, "zeta"), "0.66");
  EXPECT_EQ(z.cell(3, "zeta_over_max"), "0.7575757575757576");  // 0.5 / 0.66
}

