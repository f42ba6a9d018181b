// Outputs a user can trust (issue 18): every file written atomically with no temporary left
// behind, the extension choosing the format or refused, input run folders never written by
// plot and render, unknown quantities refused, --force before overwriting, VTK read errors as
// one plain sentence, a run folder ending with its plots, bench never installing.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "io/output_file.hpp"
#include "run_util.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;
using namespace testing_util;


// A finished tiny run with two VTK frames; its folder is the input below and must not change.
std::string vtk_run() {
  std::string out;
  const std::string d =
      shared_run("outputs", tiny_scene(0.5, 0.5, 0.5) + "[output]\nvtk_interval = 0.75\n", {"-j1", "-q"}, &out);
  EXPECT_FALSE(d.empty()) << out;
  return d;
}

TEST(AtomicWrite, AFailedWriteLeavesTheTargetAndNoTemporary) {
  const std::string dir = fresh_dir("atomic");
  const std::string f = dir + "/a.txt";
  write_text_atomic(f, "first");
  EXPECT_THROW(write_atomic(f,
                            [](const std::string& tmp) {
                              write_file(tmp, "half");
                              throw std::runtime_error("writer failed");
                            }),
               std::runtime_error);
  EXPECT_EQ(read_file(f), "first");
  EXPECT_EQ(listing(dir), std::vector<std::string>{f});
  EXPECT_THROW(write_text_atomic(dir, "x"), OutputError);  // a folder is not a file
  fs::remove_all(dir);
}

TEST(RenderOutput, AFolderOrAnUnknownExtensionIsRefusedBeforeDrawing) {
  const std::string run = vtk_run();
  const auto run_before = listing(run);
  const std::string dir = fresh_dir("render-out");
  std::string out;
  EXPECT_EQ(run_cli({"render", run, "--out", dir + "/", "--width", "64", "--height", "48"}, &out, {}, 60), 2);
  EXPECT_TRUE(has(out, "output '" + dir + "/' is a folder")) << out;
  EXPECT_EQ(run_cli({"render", run, "--out", dir + "/x.bmp", "--width", "64", "--height", "48"}, &out, {}, 60), 2);
  EXPECT_TRUE(has(out, "has the extension '.bmp'; allowed: .png, .jpg, .jpeg")) << out;
  EXPECT_TRUE(fs::is_empty(dir)) << "a temporary or a picture was left in " << dir;
  // .jpg is a JPEG, .png a PNG.
  ASSERT_EQ(run_cli({"render", run, "--out", dir + "/x.jpg", "--width", "64", "--height", "48"}, &out, {}, 120), 0) << out;
  ASSERT_EQ(run_cli({"render", run, "--out", dir + "/x.png", "--width", "64", "--height", "48"}, &out, {}, 120), 0) << out;
  EXPECT_EQ(read_file(dir + "/x.jpg").substr(0, 3), "\xFF\xD8\xFF");
  EXPECT_EQ(read_file(dir + "/x.png").substr(1, 3), "PNG");
  // An existing picture is kept without --force.
  const std::string png = read_file(dir + "/x.png");
  EXPECT_EQ(run_cli({"render", run, "--out", dir + "/x.png", "--width", "32", "--height", "24"}, &out, {}, 60), 2);
  EXPECT_TRUE(has(out, "exists; use --force to overwrite it")) << out;
  EXPECT_EQ(read_file(dir + "/x.png"), png);
  EXPECT_EQ(run_cli({"render", run, "--out", dir + "/x.png", "--width", "32", "--height", "24", "--force"}, &out, {}, 120), 0);
  EXPECT_NE(read_file(dir + "/x.png"), png);
  EXPECT_EQ(listing(dir), (std::vector<std::string>{dir + "/x.jpg", dir + "/x.png"}));
  EXPECT_EQ(listing(run), run_before) << "render wrote into its input run folder";
  fs::remove_all(dir);
}

TEST(RenderOutput, ATruncatedVtuIsOnePlainSentenceNamingIt) {
  const std::string run = vtk_run();
  const std::string dir = fresh_dir("render-trunc");
  fs::copy(run, dir + "/run", fs::copy_options::recursive);
  std::string last;
  for (auto& e : fs::directory_iterator(dir + "/run/vtk"))
    if (e.path().extension() == ".vtu" && e.path().string() > last) last = e.path().string();
  ASSERT_FALSE(last.empty());
  const std::string full = read_file(last);
  write_file(last, full.substr(0, full.size() / 3));
  std::string out;
  EXPECT_EQ(run_cli({"render", dir + "/run", "--out", dir + "/p.png", "--width", "64", "--height", "48"}, &out, {}, 60), 2);
  EXPECT_TRUE(has(out, "error: cannot read '" + dir + "/run/" + fs::path(last).parent_path().filename().string() + "/" +
                           fs::path(last).filename().string() + "': it is not a complete VTK XML unstructured grid"))
      << out;
  EXPECT_FALSE(has(out, "\x1b")) << "ANSI codes in: " << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_FALSE(fs::exists(dir + "/p.png"));
  fs::remove_all(dir);
}

TEST(PlotOutput, WritesOnlyIntoOutAndRefusesUnknownQuantities) {
  const std::string run = vtk_run();
  const auto run_before = listing(run);
  const std::string dir = fresh_dir("plot-out");
  std::string out;
  ASSERT_EQ(run_cli({"plot", run, "-o", dir + "/figs"}, &out, {}, 120), 0) << out;
  EXPECT_TRUE(fs::exists(dir + "/figs/profiles.png"));
  EXPECT_TRUE(fs::exists(dir + "/figs/timeseries.png"));
  EXPECT_EQ(run_cli({"plot", run, run, "-o", dir + "/b", "--quantities", "phi,bogus"}, &out, {}, 60), 2);
  EXPECT_TRUE(has(out, "unknown quantity 'bogus'")) << out;
  EXPECT_EQ(run_cli({"plot", run, run, "-o", dir + "/c", "--param", "nosuch"}, &out, {}, 60), 2);
  EXPECT_TRUE(has(out, "--param nosuch: run '" + run + "' has no number 'nosuch'")) << out;
  EXPECT_EQ(run_cli({"plot", run, "-o", run}, &out, {}, 60), 2);
  EXPECT_TRUE(has(out, "is the run folder")) << out;
  EXPECT_FALSE(fs::exists(dir + "/b"));
  EXPECT_FALSE(fs::exists(dir + "/c"));
  EXPECT_EQ(listing(run), run_before) << "plot wrote into its input run folder";
  fs::remove_all(dir);
}

TEST(CompareOutput, CsvIsNotOverwrittenWithoutForce) {
  const std::string run = vtk_run();
  const std::string dir = fresh_dir("compare-csv");
  write_file(dir + "/t.csv", "precious");
  std::string out;
  EXPECT_EQ(run_cli({"compare", run, "--csv", dir + "/t.csv"}, &out, {}, 60), 2);
  EXPECT_TRUE(has(out, "'" + dir + "/t.csv' exists; use --force to overwrite it")) << out;
  EXPECT_EQ(read_file(dir + "/t.csv"), "precious");
  EXPECT_EQ(run_cli({"compare", run, "--csv", dir + "/t.csv", "--force"}, &out, {}, 60), 0) << out;
  EXPECT_TRUE(has(read_file(dir + "/t.csv"), "theta_deg")) << read_file(dir + "/t.csv");
  fs::remove_all(dir);
}

// A run folder ends with its plots unless output.plots = false; its numbers are shortest
// round-trip text and final_state.h5 carries units.
TEST(RunOutput, PlotsByDefaultShortNumbersAndUnits) {
  const std::string run = vtk_run();
  EXPECT_TRUE(fs::exists(run + "/plots/profiles.png"));
  EXPECT_TRUE(fs::exists(run + "/plots/timeseries.png"));
  const std::string scene = read_file(run + "/scene.toml");
  EXPECT_TRUE(has(scene, "kt_over_kn = ")) << scene;
  EXPECT_FALSE(has(scene, "99999999")) << scene;
  EXPECT_FALSE(has(scene, "00000000")) << scene;
  const std::string ts = read_file(run + "/timeseries.csv");
  EXPECT_FALSE(has(ts, "99999999")) << ts.substr(0, 400);
  hid_t f = H5Fopen((run + "/final_state.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_GT(H5Aexists_by_name(f, "/grains/velocity", "unit", H5P_DEFAULT), 0);
  EXPECT_GT(H5Aexists_by_name(f, "/", "units", H5P_DEFAULT), 0);
  H5Fclose(f);
  const std::string dir = fresh_dir("no-plots");
  write_file(dir + "/s.toml", tiny_scene(0.3, 0.3, 0.3));
  std::string out;
  ASSERT_EQ(run_cli({"run", dir + "/s.toml", "-o", dir + "/run", "-q", "-j1", "--set", "output.plots=false"}, &out, {}, 300), 0)
      << out;
  EXPECT_FALSE(fs::exists(dir + "/run/plots"));
  fs::remove_all(dir);
}

TEST(BenchPeers, AMissingPeerIsNamedWithItsPackageNeverInstalled) {
  const std::string dir = fresh_dir("bench-peer");
  const std::string path = getenv("PATH") ? getenv("PATH") : "";
  ::setenv("PATH", dir.c_str(), 1);  // no lmp, no apt-get, no sudo: nothing could be installed
  std::string out;
  const int rc = run_cli({"bench", "--codes", "lammps", "--quick", "--out", dir + "/b.json", "--work-dir", dir + "/w",
                          "--cache-dir", dir + "/c"},
                         &out, {}, 60);
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_TRUE(has(out, "lmp is not on PATH; install the Debian package lammps "
                       "(sudo apt-get install --no-install-recommends lammps)"))
      << out;
  EXPECT_FALSE(has(out, "installing")) << out;
  EXPECT_FALSE(fs::exists(dir + "/b.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace chute
