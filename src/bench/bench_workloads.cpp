#include "bench/bench_workloads.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <random>
#include <sstream>

#include "chute/base_builder.hpp"
#include "chute/incline.hpp"
#include "io/lammps_data.hpp"
#include "io/output_file.hpp"
#include "io/scene.hpp"
#include "model/stable_hash.hpp"

namespace chute {

namespace fs = std::filesystem;

std::vector<BenchWorkload> bench_workloads() {
  std::vector<BenchWorkload> w;
  {
    // LAMMPS's own chute benchmark (bench/in.chute): Silbert's model, monodisperse grains,
    // 32,000 grains including the frozen base, k_n = 2e5, γ_n = 50 per unit effective mass,
    // k_t = 2/7 k_n, no tangential damping (dampflag 0), μ = 0.5, dt = 1e-4, θ = 26°.
    BenchWorkload b;
    b.name = "lammps_chute";
    b.title = "LAMMPS chute benchmark: 32,000 grains (40 x 20 d), k_n = 2e5, dt = 1e-4, 26 deg";
    b.scene = R"(name = "bench-lammps-chute"
seed = 11
[box]
lx = 40.0
ly = 20.0
h = 0.0
[grains]
d_min = 1.0
d_max = 1.0
[contact]
k_n = 2.0e5
kt_over_kn = 0.2857142857142857
damping = "per_mass"
gamma_n = 50.0
gamma_t = 0.0
mu = 0.5
[time]
dt = 1.0e-4
[flow]
theta_deg = 26.0
)";
    b.theta_deg = 26.0;
    b.total_grains = 32000;
    b.prep = {{0.1, 6.0}, {1.0, 1.0}};
    b.steps = 2000;
    b.quick_steps = 400;
    b.ke_every = 100;
    w.push_back(b);
  }
  // The paper's H/d = 20 chute on its bumpy base, LAMMPS's damping form (γ_n per unit effective
  // mass, e_n = 0.88 for a mean pair), dt = t_c / 50.
  auto paper = [](const std::string& name, const std::string& k_n) {
    return "name = \"" + name + "\"\n" + R"(seed = 5
[box]
lx = 25.3
ly = 20.0
h = 20.0
[contact]
k_n = )" + k_n + R"(
kt_over_kn = 0.2857142857142857
e_n = 0.88
damping = "per_mass"
gamma_t = 0.0
mu = 0.5
[time]
n_c = 50.0
[flow]
theta_deg = 24.0
)";
  };
  {
    BenchWorkload b;
    b.name = "paper_h20_k0_100";
    b.title = "paper H/d = 20 (25.3 x 20 d, 10,120 flowing + base), k_n = k0/100, dt = t_c/50, 24 deg";
    b.scene = paper("bench-paper-h20-k0-100", "5.6e4");
    b.theta_deg = 24.0;
    b.prep = {{0.1, 12.0}, {1.0, 4.0}};
    b.steps = 4000;
    b.quick_steps = 800;
    b.ke_every = 200;
    w.push_back(b);
  }
  {
    BenchWorkload b;
    b.name = "paper_h20_k0";
    b.title = "paper H/d = 20, k_n = k0 = 5.6e6, dt = t_c/50, 24 deg (from the k0/100 flow)";
    b.scene = paper("bench-paper-h20-k0", "5.6e6");
    b.theta_deg = 24.0;
    b.start_from = "paper_h20_k0_100";
    // Straight from k0/100 to k0 the soft overlaps spring back at 100x the force and throw the
    // bed into the air (0.3 tau after the switch only ~350 contacts were left of ~12,000): a
    // step through k0/10 and 1.5 tau at k0 let it land again as a dense flow.
    b.prep = {{0.1, 1.0}, {1.0, 1.5}};
    b.steps = 4000;
    b.quick_steps = 800;
    b.ke_every = 200;
    w.push_back(b);
  }
  return w;
}

namespace {

std::string state_key(const BenchWorkload& w, const std::vector<BenchWorkload>& all) {
  std::ostringstream o;
  o.precision(17);
  o << "bench-state-v1\n" << w.scene << '\n' << w.total_grains << '\n' << w.theta_deg << '\n';
  for (const auto& p : w.prep) o << p.k_factor << ' ' << p.duration << '\n';
  for (const auto& other : all)
    if (other.name == w.start_from) o << "from " << state_key(other, all);
  return o.str();
}


}  // namespace

Scene bench_scene(const BenchWorkload& w, const std::string& initial_state) {
  std::vector<std::string> sets;
  if (!initial_state.empty()) sets.push_back("initial_state=\"" + initial_state + "\"");
  return Scene::from_string(w.scene, sets, w.name);
}

BenchPhysics bench_physics(const BenchWorkload& w, const std::string& data_file) {
  const Scene s = bench_scene(w, "");
  const ChuteConfig c = chute_config(s);
  BenchPhysics p{};
  p.k_n = c.model.k_n;
  p.k_t = c.model.k_t;
  p.gamma_n = c.model.gamma_n;
  p.gamma_t = c.model.gamma_t;
  p.mu = c.model.mu;
  p.dt = c.model.dt;
  p.theta_deg = w.theta_deg;
  p.skin = c.neighbor.skin;
  if (!data_file.empty()) {
    const LammpsData d = read_lammps_data(data_file);
    p.grains = d.grains.size();
    p.frozen = d.grains.count_fixed();
  }
  return p;
}

std::string prepare_workload_state(const BenchWorkload& w, const std::vector<BenchWorkload>& all,
                                   const std::string& cache_dir, int threads, const LogFn& log) {
  const std::string key = state_key(w, all);
  const fs::path file = fs::path(cache_dir) / (w.name + "-" + fnv1a64_hex(key) + ".data");
  if (fs::exists(file) && cache_key_matches(file.string(), key)) return file.string();
  fs::create_directories(cache_dir);
  const auto t0 = std::chrono::steady_clock::now();

  std::vector<std::string> sets;
  sets.push_back("base.cache_dir=\"" + (fs::path(cache_dir) / "bases").string() + "\"");
  Scene scene = Scene::from_string(w.scene, sets, w.name);
  ChuteConfig cfg = chute_config(scene);
  Grains grains;
  if (!w.start_from.empty()) {
    const BenchWorkload* from = nullptr;
    for (const auto& o : all)
      if (o.name == w.start_from) from = &o;
    if (!from) throw std::runtime_error("workload " + w.name + " starts from unknown " + w.start_from);
    grains = read_lammps_data(prepare_workload_state(*from, all, cache_dir, threads, log)).grains;
  } else {
    InitialState init = prepare_initial_state(scene, cfg, threads, log);
    grains = std::move(init.grains);
    if (w.total_grains > 0) {
      const std::size_t nb = grains.size();
      if (w.total_grains <= nb) throw std::runtime_error("workload " + w.name + ": base larger than the total");
      cfg.h_nominal = double(w.total_grains - nb) / (cfg.box.lx * cfg.box.ly);
      std::mt19937_64 rng(cfg.seed);
      add_flowing_grains(grains, cfg, rng);
    }
  }
  log("preparing the " + w.name + " state (" + std::to_string(grains.size()) + " grains, once; cached in " +
      cache_dir + ") ...");
  EngineOptions eo;
  eo.threads = threads;
  eo.neighbor = cfg.neighbor;
  std::unique_ptr<Engine> e;
  for (const PrepStage& st : w.prep) {
    ModelParams m = cfg.model;
    const double sf = std::sqrt(st.k_factor);
    m.k_n *= st.k_factor;
    m.k_t *= st.k_factor;
    m.gamma_n *= sf;  // per-mass damping: same restitution at the scaled stiffness
    m.dt /= sf;       // same steps per contact
    if (!e) e = std::make_unique<Engine>(std::move(grains), cfg.box, m, eo);
    else e->set_model(m);
    tilt(*e, w.theta_deg);
    const auto steps = static_cast<std::int64_t>(std::llround(st.duration / m.dt));
    const std::int64_t chunk = std::max<std::int64_t>(1, steps / 10);
    for (std::int64_t done = 0; done < steps; done += chunk) {
      e->advance(std::min(chunk, steps - done));
      char buf[160];
      std::size_t touching = 0;
      for (auto c : e->pairs().touching) touching += c;
      std::snprintf(buf, sizeof buf, "  k_n x %.3g: t = %.2f / %.2f, kinetic energy per grain %.4g, %zu contacts",
                    st.k_factor, double(std::min(done + chunk, steps)) * m.dt, st.duration,
                    kinetic_energy(e->grains()) / double(e->grains().size()), touching);
      log(buf);
    }
  }
  write_lammps_data(file.string(), e->grains(), cfg.box,  // atomically
                    "ChuteLab benchmark state " + w.name + " (type 1 flowing, type 2 frozen base)");
  write_cache_key(file.string(), key);
  log("  prepared in " +
      std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) + " s -> " +
      file.string());
  return file.string();
}

}  // namespace chute
