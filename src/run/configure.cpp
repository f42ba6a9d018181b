#include "run/configure.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <random>
#include <sstream>

#include "chute/base_builder.hpp"
#include "io/guarded_read.hpp"
#include "io/lammps_data.hpp"
#include "io/output_file.hpp"
#include "io/state_file.hpp"
#include "model/number_text.hpp"
#include "model/stable_hash.hpp"
#include "run/install_paths.hpp"

namespace chute {

namespace fs = std::filesystem;

static std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Bytes one grain costs at run time (arrays, pair list with history, positions at the last
// build, force buffers): an upper estimate, so only sizes that cannot fit are refused.
constexpr double kBytesPerGrain = 400.0;

// "More grains than fit": the grain count must fit the 32-bit grain ids, and the grains
// (flowing + base, or the packing poured to cut the base from, whichever is larger) must fit
// in this machine's memory.
static void check_grains_fit(const Scene& s, const ChuteConfig& c) {
  const double area = c.box.lx * c.box.ly;
  const double flowing = c.h_nominal * area;
  const double rho = c.density();
  const double base = 0.6 * area * (c.base.depth + c.d_max) * rho;
  const double pour = 0.6 * area * c.base.pack_height * rho + area;
  const double total = std::max(flowing + base, pour);
  const double id_limit = 2147483647.0;
  const double mem = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
  const double mem_limit = mem > 0 ? mem / kBytesPerGrain : id_limit;
  if (total <= std::min(id_limit, mem_limit)) return;
  const double limit = total > id_limit ? id_limit : mem_limit;
  const std::string why = total > id_limit ? "grain ids are 32-bit"
                                           : "this machine's " + fmt(mem / 1e9) + " GB of memory at about " +
                                                 fmt(kBytesPerGrain) + " bytes per grain";
  const std::string what = "gives about " + integer_text(std::round(total)) + " grains in a " + fmt(c.box.lx) +
                           " x " + fmt(c.box.ly) + " d box; at most " + integer_text(std::floor(limit)) + " fit (" +
                           why + ")";
  if (flowing + base >= pour) {
    const double hmax = (limit - base) / area;
    throw SceneError("box.h", "value " + fmt(c.h_nominal) + " " + what + "; allowed: " +
                                  (hmax > 0 ? "box.h <= " + fmt(hmax) + " or a smaller box"
                                            : "a smaller box (its base alone needs about " + integer_text(std::round(base)) + " grains)"));
  }
  throw SceneError("base.pack_height", "value " + fmt(c.base.pack_height) + " " + what +
                                           " while pouring the base; allowed: a smaller box or packing");
}

void check_input_files(const Scene& s) {
  const std::string init = s.resolve_path(s.str("initial_state"));
  if (init.empty()) return;
  std::error_code ec;
  if (!fs::exists(init, ec))
    throw SceneError("initial_state", "file '" + init + "' does not exist; allowed: a ChuteLab state file (.h5) or a LAMMPS data file");
  if (!fs::is_regular_file(init, ec))
    throw SceneError("initial_state", "'" + init + "' is not a regular file; allowed: a ChuteLab state file (.h5) or a LAMMPS data file");
  if (::access(init.c_str(), R_OK) != 0)
    throw SceneError("initial_state", "file '" + init + "' is not readable");
}

ChuteConfig chute_config(const Scene& s) {
  ChuteConfig c;
  c.box.lx = s.num("box.lx");
  c.box.ly = s.num("box.ly");
  c.h_nominal = s.num("box.h");
  c.d_min = s.num("grains.d_min");
  c.d_max = s.num("grains.d_max");
  c.seed = static_cast<std::uint64_t>(s.integer("seed"));
  auto& m = c.model;
  m.k_n = s.num("contact.k_n");
  m.k_t = s.num("contact.kt_over_kn") * m.k_n;
  m.e_n = s.num("contact.e_n");
  m.mu = s.num("contact.mu");
  m.gamma_t = s.num("contact.gamma_t");
  const std::string damp = s.str("contact.damping");
  m.damping = damp == "per_mass" ? DampingKind::PerMass
              : damp == "none"   ? DampingKind::None
                                 : DampingKind::Restitution;
  if (m.damping == DampingKind::PerMass)
    m.gamma_n = s.num("contact.gamma_n") > 0 ? s.num("contact.gamma_n") : gamma_per_mass_for(m.k_n, m.e_n);

  const StepLimits lim = step_limits(m, c.d_min, c.d_max);
  c.t_contact = lim.t_contact_mean;
  if (s.num("time.dt") > 0) {
    m.dt = s.num("time.dt");
    if (m.dt > lim.dt_stable)
      throw SceneError("time.dt", "value " + fmt(m.dt) + " exceeds the stability bound " +
                                      fmt(lim.dt_stable) + " of the stiffest pair (two grains of d = " +
                                      fmt(c.d_min) + " at k_n = " + fmt(m.k_n) +
                                      "); allowed: (0, " + fmt(lim.dt_stable) + "]");
  } else {
    const double n_c = s.num("time.n_c") > 0 ? s.num("time.n_c") : 50.0;
    if (n_c < 4.0)
      throw SceneError("time.n_c", "value " + fmt(n_c) + " is below 4 steps per contact; allowed: [4, 1e6] (or 0 for the default 50)");
    m.dt = lim.t_contact_mean / n_c;
    if (m.dt > lim.dt_stable)
      throw SceneError("time.n_c", "value " + fmt(n_c) + " gives dt = " + fmt(m.dt) +
                                       " beyond the stability bound " + fmt(lim.dt_stable) +
                                       "; allowed: n_c >= " + fmt(lim.t_contact_mean / lim.dt_stable));
  }
  c.base.depth = s.num("base.depth");
  c.base.pack_height = s.num("base.pack_height");
  c.base.k_n = s.num("base.k_n");
  c.base.e_n = s.num("base.e_n");
  c.base.mu = s.num("base.mu");
  c.base.settle_ke = s.num("base.settle_ke");
  c.base.max_time = s.num("base.max_time");
  if (c.base.depth >= c.base.pack_height - 1.0)
    throw SceneError("base.depth", "value " + fmt(c.base.depth) + " must be at least 1 d below base.pack_height = " +
                                       fmt(c.base.pack_height));
  c.neighbor.skin = s.num("neighbor.skin");
  c.neighbor.sort = s.boolean("neighbor.sort");
  const double cut = c.d_max + c.neighbor.skin;
  for (const char* k : {"box.lx", "box.ly"})
    if (s.num(k) < 3.0 * cut)
      throw SceneError(k, "value " + fmt(s.num(k)) + " is smaller than three neighbour cells (3 × (d_max + skin) = " +
                              fmt(3 * cut) + "); allowed: >= " + fmt(3 * cut));
  check_grains_fit(s, c);
  const double ck = s.num("checkpoint.interval");
  if (ck > 0 && ck < m.dt)
    throw SceneError("checkpoint.interval", "value " + fmt(ck) + " is shorter than one time step (dt = " +
                                                fmt(m.dt) + "); allowed: 0 (only when interrupted) or >= " + fmt(m.dt));

  if (s.stage_count() == 0) {
    c.stages = default_protocol(s.num("protocol.erase_theta_deg"), s.num("protocol.erase_duration"),
                                s.num("flow.theta_deg"), s.num("protocol.relax_duration"),
                                s.num("protocol.measure_duration"));
  } else {
    for (std::size_t i = 0; i < s.stage_count(); ++i)
      c.stages.push_back({s.stage_str(i, "name"), s.stage_num(i, "theta_deg"), s.stage_num(i, "duration"),
                          s.stage_bool(i, "measure"), stage_end_from_string(s.stage_str(i, "until")),
                          s.stage_num(i, "min_duration")});
  }
  return c;
}

std::string default_cache_dir() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/chutelab";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/chutelab";
  return ".chutelab-cache";
}

// Everything the base depends on, so a cached base is reused only for the same recipe. The
// kernels' build is part of it: the portable and x86-64-v4 builds of a package pour bases that
// differ in their last bits, and a run must not depend on which of them filled the cache first.
std::string base_recipe(const ChuteConfig& c) {
  std::ostringstream o;
  o.precision(17);
  o << "v1 " << kernel_build() << ' ' << c.box.lx << ' ' << c.box.ly << ' ' << c.d_min << ' ' << c.d_max << ' ' << c.seed
    << ' ' << c.base.depth << ' ' << c.base.pack_height << ' ' << c.base.k_n << ' ' << c.base.e_n
    << ' ' << c.base.mu << ' ' << c.base.settle_ke << ' ' << c.base.max_time << ' '
    << c.model.k_t / c.model.k_n << ' ' << c.neighbor.skin;
  return o.str();
}

namespace {
// Every grain's diameter within the scene's [d_min, d_max]: the time step is derived from d_min
// and the neighbour cut-off from d_max, so a smaller or larger grain breaks one of them.
void check_state_radii(const Grains& g, const ChuteConfig& cfg, const std::string& file) {
  if (g.size() == 0) throw SceneError("initial_state", "'" + file + "' holds no grains");
  const auto [lo, hi] = std::minmax_element(g.r.begin(), g.r.end());
  const double tol = 1e-9 * cfg.d_max;
  if (2 * *lo < cfg.d_min - tol || 2 * *hi > cfg.d_max + tol)
    throw SceneError("initial_state", "the grains of '" + file + "' have diameters " + fmt(2 * *lo) + " to " +
                                          fmt(2 * *hi) + " d, outside the scene's grains.d_min = " + fmt(cfg.d_min) +
                                          " to grains.d_max = " + fmt(cfg.d_max) +
                                          " (the time step and neighbour cut-off come from these); allowed: "
                                          "grains.d_min and grains.d_max spanning the file's diameters");
}

void check_state_box(const Box& box, const ChuteConfig& cfg, const char* what) {
  if (std::fabs(box.lx - cfg.box.lx) > 1e-9 || std::fabs(box.ly - cfg.box.ly) > 1e-9)
    throw SceneError("initial_state", std::string(what) + " box " + fmt(box.lx) + " x " + fmt(box.ly) +
                                          " differs from the scene's box.lx x box.ly = " + fmt(cfg.box.lx) + " x " +
                                          fmt(cfg.box.ly) + "; allowed: box.lx = " + fmt(box.lx) +
                                          ", box.ly = " + fmt(box.ly));
}
}  // namespace

std::unique_ptr<InitialState> load_initial_state_file(const Scene& scene, const ChuteConfig& cfg) {
  const std::string init = scene.resolve_path(scene.str("initial_state"));
  if (init.empty()) return nullptr;
  check_input_files(scene);
  auto out = std::make_unique<InitialState>();
  if (!is_hdf5_file(init)) {
    // A LAMMPS data file (type 2 = frozen base): grains only, the engine evaluates forces.
    LammpsData d;
    try {
      d = read_lammps_data(init);
    } catch (const std::exception& e) {
      throw SceneError("initial_state", std::string("cannot read '") + init + "' as a LAMMPS data file: " + e.what());
    }
    check_state_box(d.box, cfg, "the data file's");
    check_state_radii(d.grains, cfg, init);
    out->grains = std::move(d.grains);
    out->n_base = out->grains.count_fixed();
    out->n_flowing = out->grains.size() - out->n_base;
    out->z_base = out->n_base ? base_surface_height(out->grains, cfg.box) : 0.0;
    out->base_source = init;
    return out;
  }
  StateMeta meta;
  try {
    probe_read(init, [&] { (void)read_state(init); });  // a file from elsewhere: libhdf5 may crash on it
    out->state = std::make_unique<EngineState>(read_state(init, &meta));
  } catch (const std::exception& e) {
    throw SceneError("initial_state", std::string("cannot read '") + init + "' as a ChuteLab state: " + e.what());
  }
  check_state_box(meta.box, cfg, "the state's");
  check_state_radii(out->state->grains, cfg, init);
  out->z_base = meta.z_base;
  out->theta_deg = meta.theta_deg;
  out->n_base = out->state->grains.count_fixed();
  out->n_flowing = out->state->grains.size() - out->n_base;
  out->base_source = init;
  return out;
}

std::string base_cache_file(const Scene& scene, const ChuteConfig& cfg) {
  std::string dir = scene.str("base.cache_dir");
  if (dir.empty()) dir = default_cache_dir();
  // A defined hash: a rebuilt binary finds its bases again.
  return (fs::path(dir) / ("base-" + fnv1a64_hex(base_recipe(cfg)) + ".h5")).string();
}

InitialState prepare_initial_state(const Scene& scene, const ChuteConfig& cfg, int threads,
                                   const LogFn& log) {
  InitialState out;
  if (auto loaded = load_initial_state_file(scene, cfg)) return std::move(*loaded);

  Grains base;
  double z_top = 0;
  const bool use_cache = scene.boolean("base.cache");
  const fs::path file = base_cache_file(scene, cfg);
  const std::string dir = file.parent_path().string();
  bool loaded = false;
  if (use_cache && fs::exists(file) && cache_key_matches(file.string(), base_recipe(cfg))) {
    try {
      probe_read(file.string(), [&] { (void)read_grains(file.string()); });
      base = read_grains(file.string(), nullptr, &z_top);
      loaded = true;
      out.base_source = "cache:" + file.string();
    } catch (const std::exception& e) {
      log(std::string("cached base unreadable (") + e.what() + "), rebuilding");
    }
  }
  if (!loaded) {
    log("pouring the bumpy base (" + fmt(cfg.box.lx) + " x " + fmt(cfg.box.ly) + " d, seed " +
        std::to_string(cfg.seed) + ") ...");
    const auto t0 = std::chrono::steady_clock::now();
    BaseResult br = build_base(cfg, threads);
    out.base_build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    log("base: " + std::to_string(br.base.size()) + " grains after " + fmt(br.settle_time) +
        " time units of pouring (" + fmt(out.base_build_s) + " s)");
    base = std::move(br.base);
    z_top = br.z_top_layer;
    out.base_source = "built";
    if (use_cache) {
      try {
        write_atomic(file.string(), [&](const std::string& tmp) { write_grains(tmp, base, cfg.box, z_top); });
        write_cache_key(file.string(), base_recipe(cfg));
        trust_file(file.string());  // ours: later runs in this process read it without a probe
      } catch (const std::exception& e) {
        log(std::string("could not cache the base: ") + e.what());
      }
    }
  }
  out.n_base = base.size();
  out.z_base = base_surface_height(base, cfg.box);
  std::mt19937_64 rng(cfg.seed);
  add_flowing_grains(base, cfg, rng);
  out.n_flowing = base.size() - out.n_base;
  out.grains = std::move(base);
  return out;
}

std::unique_ptr<Engine> make_engine(InitialState& init, const ChuteConfig& cfg, int threads) {
  EngineOptions eo;
  eo.threads = threads;
  eo.neighbor = cfg.neighbor;
  return init.state ? std::make_unique<Engine>(std::move(*init.state), cfg.box, cfg.model, eo)
                    : std::make_unique<Engine>(std::move(init.grains), cfg.box, cfg.model, eo);
}

}  // namespace chute
