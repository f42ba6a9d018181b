#include "render_bench.hpp"

#include <unistd.h>

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "chute/incline.hpp"
#include "grain_dataset.hpp"
#include "grain_renderer.hpp"
#include "image.hpp"
#include "offscreen_gl.hpp"
#include "vtk_series.hpp"

namespace chute {

namespace fs = std::filesystem;

namespace {

using clk = std::chrono::steady_clock;
double elapsed_s(clk::time_point t) { return std::chrono::duration<double>(clk::now() - t).count(); }
// CPU seconds of the whole process (all threads, llvmpipe's included): on a busy machine the
// wall time says little, the CPU time per frame still does.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// The paper's box (25.3 d x 20 d) filled to N grains: a lattice of spacing ~1 d with jitter and
// polydispersity, on one layer of base grains; neighbours closer than contact touch, a third of
// the contacts sliding.
struct BenchState {
  Grains g;
  Box box;
  ModelParams model;
  std::vector<ContactRecord> contacts;
  EnergyTally energy;
  Snapshot snapshot() const {
    return Snapshot{{g, box, model, 123.4, 1234000, incline_gravity(24.0), &contacts, energy, 0.0}, 24.0, 0.5, "bench", true};
  }
};

BenchState make_state(std::size_t n_flow) {
  BenchState s;
  s.box.lx = 25.3;
  s.box.ly = 20.0;
  const int nx = 25, ny = 20;
  const int nz = int((n_flow + nx * ny - 1) / (nx * ny));
  const double ax = s.box.lx / nx, ay = s.box.ly / ny;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0), d(0.9, 1.1), p01(0.0, 1.0);
  const double rho = density_for_unit_mean_mass(0.9, 1.1);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) s.g.add(Vec3((ix + 0.5) * ax, (iy + 0.5) * ay, 0.0), 0.5 * d(rng), rho, true);
  std::size_t placed = 0;
  for (int iz = 1; iz <= nz && placed < n_flow; ++iz)
    for (int iy = 0; iy < ny && placed < n_flow; ++iy)
      for (int ix = 0; ix < nx && placed < n_flow; ++ix, ++placed) {
        const std::size_t k = s.g.add(Vec3((ix + 0.5 + 0.15 * u(rng)) * ax, (iy + 0.5 + 0.15 * u(rng)) * ay,
                                           iz * 0.98 + 0.1 * u(rng)),
                                      0.5 * d(rng), rho, false);
        s.g.v[k] = Vec3(0.05 * iz + 0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
        s.g.w[k] = Vec3(u(rng), u(rng), u(rng));
      }
  // Contacts between lattice neighbours (+x, +y, +z) that overlap, periodic in x and y.
  const std::size_t base = std::size_t(nx) * ny;
  auto index = [&](int ix, int iy, int iz) -> long {
    const long k = iz == 0 ? long(((iy + ny) % ny) * nx + (ix + nx) % nx)
                           : long(base + std::size_t(iz - 1) * base + std::size_t(((iy + ny) % ny) * nx + (ix + nx) % nx));
    return k < long(s.g.size()) ? k : -1;
  };
  for (int iz = 1; iz <= nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const long i = index(ix, iy, iz);
        if (i < 0) continue;
        const int nb[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, -1}};
        for (const auto& o : nb) {
          const long j = index(ix + o[0], iy + o[1], iz + o[2]);
          if (j < 0) continue;
          const int sx = ix + o[0] >= nx ? 1 : 0, sy = iy + o[1] >= ny ? 1 : 0;
          const Vec3 xj = s.g.x[j] + Vec3(sx * s.box.lx, sy * s.box.ly, 0);
          const Vec3 dv = s.g.x[i] - xj;
          const double ov = s.g.r[i] + s.g.r[j] - dv.norm();
          if (ov <= 0) continue;
          ContactRecord c{};
          c.i = std::int32_t(i);
          c.j = std::int32_t(j);
          c.sx = std::int8_t(sx);
          c.sy = std::int8_t(sy);
          c.n = dv.normalized();
          c.overlap = ov;
          c.fn = 1e3 * ov;
          c.sliding = p01(rng) < 0.33;
          c.ft = Vec3(0, (c.sliding ? 1.0 : 0.5 * p01(rng)) * 0.5 * c.fn, 0);
          c.point = s.g.x[i] - s.g.r[i] * c.n;
          s.contacts.push_back(c);
        }
      }
  return s;
}

struct Timing {
  double first = 0, mean = 0, min = 1e300, cull = 0, draw = 0, cpu = 0;
  std::size_t drawn = 0;
  RgbImage last;
};

Timing time_render(vtkUnstructuredGrid* grid, RenderOptions ro, int frames, const std::string& keep) {
  Timing t;
  GrainRenderer r(ro);
  auto t0 = clk::now();
  RgbImage img = r.render(grid);
  t.first = elapsed_s(t0);
  if (!keep.empty()) write_png(img, keep);
  const double c0 = cpu_now();
  for (int k = 0; k < frames; ++k) {
    t0 = clk::now();
    img = r.render(grid);
    const double s = elapsed_s(t0);
    t.mean += s / frames;
    t.min = std::min(t.min, s);
    t.cull += r.stats().cull_s / frames;
    t.draw += r.stats().draw_s / frames;
  }
  t.cpu = (cpu_now() - c0) / frames;
  t.drawn = r.stats().drawn;
  t.last = std::move(img);
  return t;
}

std::string load_average() {
  FILE* f = std::fopen("/proc/loadavg", "r");
  char buf[64] = "?";
  if (f) {
    if (std::fscanf(f, "%63s", buf) != 1) buf[0] = '?', buf[1] = 0;
    std::fclose(f);
  }
  return buf;
}

}  // namespace

int run_render_bench(const RenderBenchOptions& o) {
  try {
    const auto tb = clk::now();
    BenchState s = make_state(o.grains);
    const double build_s = elapsed_s(tb);
    const Snapshot snap = s.snapshot();
    auto t0 = clk::now();
    auto grid = grains_dataset(snap, 50.0);
    const double grains_ds = elapsed_s(t0);
    t0 = clk::now();
    auto net = contacts_dataset(snap, 50.0);
    const double contacts_ds = elapsed_s(t0);

    nlohmann::json out;
    const char* lp = std::getenv("LP_NUM_THREADS");
    out["renderer"] = offscreen_renderer_name();
    out["rasteriser_threads"] = lp ? std::string(lp) : std::to_string(std::thread::hardware_concurrency()) + " (all cores)";
    out["grains"] = s.g.size();
    out["flowing_grains"] = s.g.size() - s.g.count_fixed();
    out["contacts"] = s.contacts.size();
    out["size"] = std::to_string(o.width) + "x" + std::to_string(o.height);
    out["state_build_s"] = build_s;
    out["load_average"] = load_average();

    RenderOptions ro;
    ro.width = o.width;
    ro.height = o.height;
    for (ColorBy c : {ColorBy::Sliding, ColorBy::Velocity}) {
      ro.color = c;
      RgbImage culled;
      for (bool cull : {true, false}) {
        ro.cull_hidden = cull;
        Timing t = time_render(grid, ro, o.frames, c == ColorBy::Sliding && cull ? o.keep_png : "");
        if (cull) culled = std::move(t.last);
        else out["render"][std::string(to_string(c))]["same_picture_as_no_culling"] = culled.rgb == t.last.rgb;
        out["render"][std::string(to_string(c)) + (cull ? "" : "_no_culling")] = {
            {"first_frame_s", t.first}, {"mean_frame_s", t.mean}, {"min_frame_s", t.min},
            {"cull_s", t.cull},          {"draw_and_read_s", t.draw}, {"grains_drawn", t.drawn},
            {"cpu_per_frame_s", t.cpu}};
      }
    }
    const fs::path dir = fs::temp_directory_path() / ("chutelab_bench_render_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    for (Compressor c : {Compressor::ZLib, Compressor::LZ4, Compressor::None}) {
      const char* name = c == Compressor::ZLib ? "zlib" : c == Compressor::LZ4 ? "lz4" : "none";
      double tg = 0, tc = 0;
      const int reps = std::max(1, o.frames);
      for (int k = 0; k < reps; ++k) {
        t0 = clk::now();
        write_vtu((dir / "g.vtu").string(), grains_dataset(snap, 50.0), c);
        tg += elapsed_s(t0) / reps;
        t0 = clk::now();
        write_vtp((dir / "c.vtp").string(), contacts_dataset(snap, 50.0), c);
        tc += elapsed_s(t0) / reps;
      }
      out["vtk_write"][name] = {{"grains_vtu_s", tg}, {"contacts_vtp_s", tc},
                                {"grains_vtu_MB", double(fs::file_size(dir / "g.vtu")) / 1e6},
                                {"contacts_vtp_MB", double(fs::file_size(dir / "c.vtp")) / 1e6}};
    }
    out["vtk_write"]["dataset_build_s"] = {{"grains", grains_ds}, {"contacts", contacts_ds}};
    fs::remove_all(dir);

    if (o.json) {
      std::printf("%s\n", out.dump(2).c_str());
      return 0;
    }
    std::printf("bench-render: %zu grains (%zu flowing), %zu contacts, %s, %s, rasteriser threads %s\n",
                std::size_t(out["grains"]), std::size_t(out["flowing_grains"]), s.contacts.size(),
                out["size"].get<std::string>().c_str(), out["renderer"].get<std::string>().c_str(),
                out["rasteriser_threads"].get<std::string>().c_str());
    std::printf("%-26s %9s %9s %9s %9s %9s %9s %9s\n", "picture (s per frame)", "first", "mean", "min", "cull",
                "draw+read", "cpu", "drawn");
    for (auto& [k, v] : out["render"].items())
      std::printf("%-26s %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %9zu\n", k.c_str(), double(v["first_frame_s"]),
                  double(v["mean_frame_s"]), double(v["min_frame_s"]), double(v["cull_s"]),
                  double(v["draw_and_read_s"]), double(v["cpu_per_frame_s"]), std::size_t(v["grains_drawn"]));
    std::printf("(wall seconds; cpu = CPU seconds of all threads per frame; load average now %s)\n",
                load_average().c_str());
    std::printf("culled pictures identical to unculled: sliding %s, velocity %s\n",
                out["render"]["sliding"]["same_picture_as_no_culling"] ? "yes" : "NO",
                out["render"]["velocity"]["same_picture_as_no_culling"] ? "yes" : "NO");
    std::printf("%-26s %9s %9s %9s %9s\n", "VTK files (s per frame)", "vtu", "vtp", "vtu MB", "vtp MB");
    for (const char* c : {"zlib", "lz4", "none"}) {
      const auto& v = out["vtk_write"][c];
      std::printf("%-26s %9.3f %9.3f %9.2f %9.2f\n", c, double(v["grains_vtu_s"]), double(v["contacts_vtp_s"]),
                  double(v["grains_vtu_MB"]), double(v["contacts_vtp_MB"]));
    }
    std::printf("(data sets from the snapshot: grains %.3f s, contacts %.3f s, included above)\n", grains_ds,
                contacts_ds);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace chute
