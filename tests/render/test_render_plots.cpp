// Plots from run folders built by hand (profiles.csv, timeseries.csv, summary.json as the
// measurement side writes them): the figures are produced, show the Bagnold line and the
// averaging window exactly when the summary has them, and survive missing files and columns.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "image.hpp"
#include "run_plots.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;

struct RunFolder {
  fs::path dir;
  explicit RunFolder(const std::string& name) {
    dir = fs::temp_directory_path() / ("chutelab_plots_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~RunFolder() { fs::remove_all(dir); }
  void write(const std::string& file, const std::string& text) const { std::ofstream(dir / file) << text; }

  // A steady flow of height h: φ = 0.58 below h - 2, Bagnold V_x with coefficient a, and
  // simple T, Z_c, χ; with all columns of the contract and one extra.
  void profiles(double h, double a, bool with_contacts = true) const {
    std::ostringstream o;
    o << "z,phi,vx,vy,vz,T" << (with_contacts ? ",Zc,chi" : "") << ",phi_err,vx_err,vy_err,vz_err,T_err"
      << (with_contacts ? ",Zc_err,chi_err" : "") << ",extra\n";
    for (int k = 0; k < 44; ++k) {
      const double z = 0.25 + 0.5 * k;
      const double phi = z < h - 2 ? 0.58 : std::max(0.0, 0.58 * (h + 1 - z) / 3);
      const double vx = a * (std::pow(h, 1.5) - std::pow(std::max(h - z, 0.0), 1.5));
      o << z << "," << phi << "," << vx << ",0,0," << 0.02 + 0.001 * z;
      if (with_contacts) o << "," << std::max(0.0, 2.2 - 0.08 * z) << "," << std::min(0.6, 0.1 + 0.03 * z);
      o << ",0.01," << 0.01 + 0.02 * vx << ",0,0,0.001" << (with_contacts ? ",0.05,0.01" : "") << ",7\n";
    }
    write("profiles.csv", o.str());
  }
  void timeseries() const {
    std::ostringstream o;
    o << "t,stage,ke,vx_mean,more\n";
    for (int k = 0; k < 200; ++k) {
      const double t = 0.5 * k;
      o << t << "," << (t < 20 ? "erase" : t < 50 ? "relax" : "measure") << "," << 1000 * (1 - std::exp(-t / 10))
        << "," << 5 * (1 - std::exp(-t / 10)) << ",1\n";
    }
    write("timeseries.csv", o.str());
  }
  void summary(double h, double a, double mu, bool fit = true) const {
    std::ostringstream o;
    o << "{\"scene\": \"constructed\", \"theta_deg\": 24.0, \"mu\": " << mu << ", \"k_n\": 5.6e6, \"H_nominal\": " << h
      << ", \"H_measured\": " << h;
    if (fit) o << ", \"bagnold\": {\"A\": " << a << ", \"r2\": 0.998}, \"averaging_window\": {\"t_start\": 50.0, \"t_end\": 99.5}";
    o << "}\n";
    write("summary.json", o.str());
  }
};

std::size_t pixels_near(const RgbImage& img, const Rgb& c, int tol) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < img.rgb.size(); k += 3) {
    int d = 0;
    for (int j = 0; j < 3; ++j) d = std::max(d, std::abs(int(img.rgb[k + j]) - int(c[j])));
    n += d <= tol;
  }
  return n;
}

TEST(RenderPlots, CsvReadByColumnName) {
  RunFolder f("csv");
  f.profiles(20, 0.08);
  f.timeseries();
  const Columns p = read_csv((f.dir / "profiles.csv").string());
  EXPECT_EQ(p.rows, 44u);
  ASSERT_NE(p.get("vx"), nullptr);
  EXPECT_NE(p.get("extra"), nullptr);
  EXPECT_EQ(p.get("nope"), nullptr);
  EXPECT_DOUBLE_EQ((*p.get("z"))[3], 1.75);
  EXPECT_NEAR((*p.get("vx"))[43], 0.08 * std::pow(20.0, 1.5), 1e-4);
  const Columns t = read_csv((f.dir / "timeseries.csv").string());
  ASSERT_EQ(t.texts.count("stage"), 1u);
  EXPECT_EQ(t.texts.at("stage")[0], "erase");
  EXPECT_EQ(t.texts.at("stage")[199], "measure");
  EXPECT_THROW(read_csv((f.dir / "missing.csv").string()), std::runtime_error);
}

TEST(RenderPlots, ProfilePlotOfARunFolderShowsTheBagnoldFit) {
  RunFolder f("profiles");
  f.profiles(20, 0.08);
  f.timeseries();
  f.summary(20, 0.08, 0.5);
  std::vector<std::string> notes;
  const auto files = plot_run(f.dir.string(), (f.dir / "plots").string(), &notes);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_TRUE(notes.empty());
  const RgbImage p = read_png((f.dir / "plots/profiles.png").string());
  EXPECT_EQ(p.width, 1800);
  EXPECT_EQ(p.height, 1100);
  EXPECT_GT(pixels_near(p, curve_colour(0), 10), 5000u);  // data points and lines
  const std::size_t fit_px = pixels_near(p, curve_colour(1), 10);
  EXPECT_GT(fit_px, 300u);  // the Bagnold line
  const RgbImage t = read_png((f.dir / "plots/timeseries.png").string());
  EXPECT_EQ(t.width, 1600);
  // The averaging window: grey (160) at opacity 90/255 over white.
  const int shade = int(std::lround(255 - (255 - 160) * 90 / 255.0));
  const std::size_t window_px = pixels_near(t, Rgb{std::uint8_t(shade), std::uint8_t(shade), std::uint8_t(shade)}, 3);
  EXPECT_GT(window_px, 50000u);

  // Without a fit and window in the summary: no fit line, no shading.
  f.summary(20, 0.08, 0.5, false);
  ASSERT_EQ(plot_run(f.dir.string(), (f.dir / "plots").string()).size(), 2u);
  EXPECT_LT(pixels_near(read_png((f.dir / "plots/profiles.png").string()), curve_colour(1), 10), fit_px / 20);
  EXPECT_LT(pixels_near(read_png((f.dir / "plots/timeseries.png").string()),
                        Rgb{std::uint8_t(shade), std::uint8_t(shade), std::uint8_t(shade)}, 3),
            window_px / 20);
}

// Pictures drawn on a worker thread, then on this thread, then on two threads at once (a demo's
// panels plot their run folders on its workers, the demo its figure on the main thread): each
// thread draws in its own context, so none fails and all give the same image.
TEST(RenderPlots, AnyThreadDrawsAndTheImagesAgree) {
  RunFolder f("threads");
  f.profiles(20, 0.08);
  f.timeseries();
  f.summary(20, 0.08, 0.5);
  auto draw = [&](const std::string& sub) {
    try {
      return plot_run(f.dir.string(), (f.dir / sub).string()).size();
    } catch (const std::exception& e) {
      ADD_FAILURE() << sub << ": " << e.what();
      return std::size_t(0);
    }
  };
  std::size_t n_worker = 0, n_a = 0, n_b = 0;
  std::thread([&] { n_worker = draw("worker"); }).join();
  EXPECT_EQ(n_worker, 2u);
  EXPECT_EQ(draw("main"), 2u);
  std::thread a([&] { n_a = draw("a"); }), b([&] { n_b = draw("b"); });
  a.join();
  b.join();
  EXPECT_EQ(n_a, 2u);
  EXPECT_EQ(n_b, 2u);
  auto bytes = [&](const std::string& sub) {
    std::ifstream in(f.dir / sub / "profiles.png", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string ref = bytes("main");
  EXPECT_FALSE(ref.empty());
  for (const char* sub : {"worker", "a", "b"}) EXPECT_EQ(bytes(sub), ref) << sub;
}

TEST(RenderPlots, MissingFilesAndColumnsAreNotFatal) {
  RunFolder f("missing");
  f.profiles(10, 0.1, false);  // no Zc, chi; no timeseries.csv, no summary.json
  std::vector<std::string> notes;
  const auto files = plot_run(f.dir.string(), (f.dir / "plots").string(), &notes);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_TRUE(fs::exists(f.dir / "plots/profiles.png"));
  EXPECT_FALSE(fs::exists(f.dir / "plots/timeseries.png"));
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[0], "no summary.json");
  EXPECT_EQ(notes[1], "no timeseries.csv");
  const RunData run = load_run(f.dir.string());
  EXPECT_THROW(timeseries_figure(run), std::runtime_error);
  const Figure fig = profiles_figure(run);
  ASSERT_EQ(fig.panels.size(), 5u);
  EXPECT_TRUE(fig.panels[3].curves[0].x.empty());  // Z_c: nothing to draw
  EXPECT_EQ(fig.panels[3].empty_note, "no column 'Zc'");
}

TEST(RenderPlots, DepthAveragesAndSweepFigures) {
  std::vector<std::unique_ptr<RunFolder>> folders;
  std::vector<RunData> runs;
  const double mus[3] = {0.3, 0.5, 0.8}, as[3] = {0.12, 0.08, 0.1};
  for (int k = 0; k < 3; ++k) {
    folders.push_back(std::make_unique<RunFolder>("sweep" + std::to_string(k)));
    folders.back()->profiles(20, as[k]);
    folders.back()->summary(20, as[k], mus[k]);
    runs.push_back(load_run(folders.back()->dir.string()));
  }
  // φ = 0.58 on every bin below z = 18 = 0.9 H.
  EXPECT_DOUBLE_EQ(depth_average(runs[0], "phi", {0.0, 0.85}), 0.58);
  // χ = 0.1 + 0.03 z on 0 ≤ z ≤ 10 (bins z = 0.25 ... 9.75): mean z = 5.
  EXPECT_NEAR(depth_average(runs[0], "chi", {0.0, 0.5}), 0.25, 1e-12);
  EXPECT_NEAR(depth_average(runs[0], "Zc", {0.0, 0.5}), 2.2 - 0.08 * 5, 1e-12);
  EXPECT_NEAR(run_quantity(runs[0], "zeta", {0.0, 0.5}), 0.25 * (2.2 - 0.4), 1e-12);
  EXPECT_EQ(run_quantity(runs[1], "summary.bagnold.A"), 0.08);
  EXPECT_TRUE(std::isnan(depth_average(runs[0], "nope")));

  const Figure par = parameter_figure(runs, "mu", {"phi", "summary.bagnold.A"}, {0.0, 0.85});
  ASSERT_EQ(par.panels.size(), 2u);
  const Curve& a = par.panels[1].curves[0];
  ASSERT_EQ(a.x.size(), 3u);
  EXPECT_EQ(a.x[0], 0.3);
  EXPECT_EQ(a.y[0], 0.12);
  EXPECT_EQ(a.y[2], 0.1);
  const RgbImage pi = render_figure(par);
  EXPECT_GT(pixels_near(pi, curve_colour(0), 10), 100u);

  const Figure ov = profile_overlay_figure(runs, {"μ = 0.3", "μ = 0.5", "μ = 0.8"});
  ASSERT_EQ(ov.panels.size(), 6u);  // φ, V_x, T, Z_c, χ and the paper's T / T_max inset
  // V_x: each run's symbols followed by its Bagnold line A [H^1.5 - (H - z)^1.5].
  ASSERT_EQ(ov.panels[1].curves.size(), 6u);
  EXPECT_EQ(ov.panels[1].curves[4].label, "μ = 0.8");
  EXPECT_TRUE(ov.panels[1].curves[0].points && !ov.panels[1].curves[0].line);
  const Curve& fit = ov.panels[1].curves[1];
  const double A = summary_number(runs[0].summary, "bagnold.A");
  ASSERT_FALSE(fit.x.empty());
  const double hb = fit.x.back();
  EXPECT_NEAR(fit.y.back(), A * std::pow(hb, 1.5), 1e-9 * std::max(1.0, fit.y.back()));
  EXPECT_EQ(fit.y.front(), 0.0);
  // T / T_max: each run's profile over its maximum in the lower half, so it peaks at 1 there.
  ASSERT_EQ(ov.panels[5].curves.size(), 3u);
  for (const Curve& c : ov.panels[5].curves) {
    double m = 0;
    for (double y : c.y) if (std::isfinite(y)) m = std::max(m, y);
    EXPECT_GE(m, 1.0 - 1e-12);
  }
  const RgbImage oi = render_figure(ov);
  for (int k = 0; k < 3; ++k) EXPECT_GT(pixels_near(oi, curve_colour(k), 10), 500u) << "run " << k;
}

}  // namespace
}  // namespace chute
