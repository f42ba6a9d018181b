// Subcommand bench: ChuteLab against LAMMPS and LIGGGHTS on the same workloads, from the same
// state, alternating codes, at 1 and 2 threads/processes; prints the table and writes bench.json.
// See docs/performance.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/bench_peers.hpp"
#include "app/bench_worker.hpp"
#include "app/bench_workloads.hpp"
#include "app/commands.hpp"

namespace chute {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct BenchArgs {
  bool quick = false;
  std::string out = "bench.json";
  std::string cache_dir, work_dir;
  std::vector<std::string> codes = {"chutelab", "lammps", "liggghts"};
  std::vector<std::string> workloads;
  std::vector<int> threads = {1, 2};
  int repeats = 0;  // 0: 3 (1 with --quick)
  double steps_scale = 1.0;
  double peer_skin = 0.0;  // 0: the same skin as ChuteLab's scene
  bool no_install = false;
  bool observers = true;
  double timeout_s = 600;
};

struct Machine {
  std::string cpu;
  int logical = 0, physical = 0;
};

Machine machine() {
  Machine m;
  std::ifstream f("/proc/cpuinfo");
  std::set<std::pair<std::string, std::string>> cores;
  std::string phys;
  for (std::string line; std::getline(f, line);) {
    auto val = [&] { const auto c = line.find(':'); return c == std::string::npos ? "" : line.substr(c + 2); };
    if (line.rfind("model name", 0) == 0 && m.cpu.empty()) m.cpu = val();
    if (line.rfind("physical id", 0) == 0) phys = val();
    if (line.rfind("core id", 0) == 0) cores.emplace(phys, val());
    if (line.rfind("processor", 0) == 0) ++m.logical;
  }
  m.physical = cores.empty() ? m.logical : static_cast<int>(cores.size());
  return m;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

// Largest relative difference of two kinetic-energy traces at their common steps.
json ke_compare(const TimedRun& a, const TimedRun& ref) {
  std::map<std::int64_t, double> r(ref.ke.begin(), ref.ke.end());
  double worst = 0, last = 0;
  std::int64_t last_step = -1, n = 0;
  for (auto [s, k] : a.ke) {
    const auto it = r.find(s);
    if (it == r.end()) continue;
    const double rel = std::fabs(k - it->second) / std::max(1e-300, std::fabs(it->second));
    worst = std::max(worst, rel);
    last = rel;
    last_step = s;
    ++n;
  }
  return {{"points", n}, {"max_rel_diff", worst}, {"rel_diff_at_last", last}, {"last_step", last_step}};
}

using Key = std::tuple<std::string, std::string, int>;  // workload, code, threads

int bench(const BenchArgs& a) {
  const auto t_start = std::chrono::steady_clock::now();
  auto log = [](const std::string& m) {
    std::printf("%s\n", m.c_str());
    std::fflush(stdout);
  };
  const int repeats = a.repeats > 0 ? a.repeats : (a.quick ? 1 : 3);
  const std::string cache = a.cache_dir.empty() ? default_cache_dir() + "/bench" : a.cache_dir;
  const std::string work = a.work_dir.empty() ? (fs::temp_directory_path() / "chutelab-bench").string() : a.work_dir;
  fs::create_directories(work);
  const std::string bdir = bench_dir();
  const Machine mach = machine();
  const int max_threads = *std::max_element(a.threads.begin(), a.threads.end());
  log("chutelab bench" + std::string(a.quick ? " --quick" : "") + ": " + mach.cpu + ", " +
      std::to_string(mach.logical) + " logical / " + std::to_string(mach.physical) + " physical cores; " +
      std::to_string(repeats) + " repeat(s)");

  // ---- the codes ----
  std::map<std::string, Peer> peers;
  json skipped = json::object();
  std::vector<std::string> codes;
  for (const auto& c : a.codes) {
    if (c == "chutelab") {
      codes.push_back(c);
      continue;
    }
    if (c != "lammps" && c != "liggghts") {
      std::fprintf(stderr, "error: unknown code '%s' (allowed: chutelab, lammps, liggghts)\n", c.c_str());
      return 2;
    }
    Peer p = find_peer(c, !a.no_install, log);
    if (!p.available()) {
      log("skipping " + c + ": " + p.note);
      skipped[c] = p.note;
      continue;
    }
    log(c + ": " + p.binary + " (Debian " + p.version + ")");
    peers[c] = p;
    codes.push_back(c);
  }

  // ---- the workloads and their states ----
  const auto all = bench_workloads();
  std::vector<BenchWorkload> ws;
  for (const auto& w : all)
    if (a.workloads.empty() || std::count(a.workloads.begin(), a.workloads.end(), w.name)) ws.push_back(w);
  if (ws.empty()) {
    std::fprintf(stderr, "error: no workload selected (known: lammps_chute, paper_h20_k0_100, paper_h20_k0)\n");
    return 2;
  }
  std::map<std::string, std::string> data, scene_file;
  std::map<std::string, BenchPhysics> phys;
  std::map<std::string, std::int64_t> steps;
  for (const auto& w : ws) {
    data[w.name] = prepare_workload_state(w, all, cache, max_threads, log);
    phys[w.name] = bench_physics(w, data[w.name]);
    if (a.peer_skin > 0) phys[w.name].skin = a.peer_skin;
    steps[w.name] = std::max<std::int64_t>(
        w.ke_every, std::llround(double(a.quick ? w.quick_steps : w.steps) * a.steps_scale / w.ke_every) * w.ke_every);
    scene_file[w.name] = (fs::path(work) / (w.name + ".toml")).string();
    // The workload's own TOML with initial_state in front (a top-level key precedes the tables).
    std::ofstream(scene_file[w.name]) << "initial_state = \"" << data[w.name] << "\"\n" << w.scene;
  }

  // ---- the runs: repeat { workload { threads { codes, rotated } } } ----
  std::map<Key, std::vector<TimedRun>> runs;
  const std::string obs_code = "chutelab+observers";
  const std::string obs_workload = "paper_h20_k0_100";
  for (int rep = 0; rep < repeats; ++rep)
    for (const auto& w : ws)
      for (int t : a.threads) {
        std::vector<std::string> order = codes;
        if (a.observers && t == max_threads && w.name == obs_workload && std::count(codes.begin(), codes.end(), "chutelab"))
          order.push_back(obs_code);
        std::rotate(order.begin(), order.begin() + (rep + t) % order.size(), order.end());
        for (const auto& c : order) {
          const std::string tag = w.name + "-" + c + "-" + std::to_string(t) + "-r" + std::to_string(rep + 1);
          TimedRun r;
          if (c == "chutelab" || c == obs_code)
            r = run_chutelab(scene_file[w.name], steps[w.name], w.ke_every, t, c == obs_code, work, tag, a.timeout_s);
          else
            r = run_peer(peers[c], bdir + "/" + c + ".in", phys[w.name], data[w.name], steps[w.name], w.ke_every, t,
                         work, tag, a.timeout_s);
          char line[300];
          if (r.ok)
            std::snprintf(line, sizeof line, "  [%d/%d] %-17s %-18s %d thr/proc: %7.2f s  %7.3f M particle-steps/s",
                          rep + 1, repeats, w.name.c_str(), c.c_str(), t, r.wall_s,
                          double(r.grains) * double(r.steps) / r.wall_s / 1e6);
          else
            std::snprintf(line, sizeof line, "  [%d/%d] %-17s %-18s %d thr/proc: FAILED (%s; log %s)", rep + 1, repeats,
                          w.name.c_str(), c.c_str(), t, r.error.c_str(), r.log_file.c_str());
          log(line);
          runs[{w.name, c, t}].push_back(r);
        }
      }

  // ---- summary ----
  json out;
  out["date"] = now_iso();
  out["quick"] = a.quick;
  out["repeats"] = repeats;
  out["machine"] = {{"cpu_model", mach.cpu}, {"logical_cores", mach.logical}, {"physical_cores", mach.physical}};
  out["versions"] = {{"chutelab", CHUTELAB_VERSION}, {"compiler", __VERSION__}};
  for (auto& [c, p] : peers) out["versions"][c] = p.version;
  out["skipped"] = skipped;
  out["note"] = "particle-steps count every grain, frozen base included (as LAMMPS counts atoms); "
                "medians over repeats; ratio_to_lammps compares the same number of threads/processes";
  std::printf("\n%-17s %-18s %4s %14s %10s %9s %8s %9s\n", "workload", "code", "thr", "M p-steps/s", "tau/s",
              "spread", "vs LAMMPS", "RSS MB");
  for (const auto& w : ws) {
    json jw;
    jw["title"] = w.title;
    jw["data_file"] = data[w.name];
    jw["grains"] = phys[w.name].grains;
    jw["frozen"] = phys[w.name].frozen;
    jw["steps_per_run"] = steps[w.name];
    const BenchPhysics& ph = phys[w.name];
    jw["physics"] = {{"k_n", ph.k_n}, {"k_t", ph.k_t}, {"gamma_n_per_mass", ph.gamma_n}, {"gamma_t", ph.gamma_t},
                     {"mu", ph.mu}, {"dt", ph.dt}, {"theta_deg", ph.theta_deg}, {"peer_skin", ph.skin}};
    std::map<std::pair<std::string, int>, double> pss;
    std::vector<std::string> shown = codes;
    if (runs.count({w.name, obs_code, max_threads})) shown.push_back(obs_code);
    for (const auto& c : shown)
      for (int t : a.threads) {
        const auto it = runs.find({w.name, c, t});
        if (it == runs.end()) continue;
        std::vector<double> walls, rss, growth, ebytes;
        std::int64_t grains = 0, nsteps = 0;
        for (const auto& r : it->second)
          if (r.ok) {
            walls.push_back(r.wall_s);
            rss.push_back(double(r.peak_rss_kb));
            growth.push_back(r.rss_growth_kb);
            ebytes.push_back(r.engine_bytes);
            grains = r.grains;
            nsteps = r.steps;
          }
        if (walls.empty()) continue;
        const double wm = median(walls);
        const double p = double(grains) * double(nsteps) / wm;
        pss[{c, t}] = p;
        const double spread = (*std::max_element(walls.begin(), walls.end()) -
                               *std::min_element(walls.begin(), walls.end())) / wm;
        json jr = {{"particle_steps_per_s", p}, {"tau_per_s", double(nsteps) * ph.dt / wm}, {"wall_s", walls},
                   {"median_wall_s", wm}, {"spread", spread}, {"peak_rss_kb", median(rss)}, {"grains", grains},
                   {"steps", nsteps}};
        if (c == "chutelab" || c == obs_code) {
          jr["engine_bytes_per_grain"] = median(ebytes) / double(grains);
          jr["rss_growth_bytes_per_grain"] = median(growth) * 1024.0 / double(grains);
        }
        jw["results"][c][std::to_string(t)] = jr;
      }
    for (const auto& c : shown)
      for (int t : a.threads) {
        if (!pss.count({c, t})) continue;
        json& jr = jw["results"][c][std::to_string(t)];
        double ratio = 0;
        if (pss.count({"lammps", t})) jr["ratio_to_lammps"] = ratio = pss[{c, t}] / pss[{"lammps", t}];
        if (t == max_threads && pss.count({c, 1}) && max_threads > 1)
          jw["results"][c]["speedup_1_to_" + std::to_string(t)] = pss[{c, t}] / pss[{c, 1}];
        char ratio_s[16] = "-";
        if (ratio > 0) std::snprintf(ratio_s, sizeof ratio_s, "%.2fx", ratio);
        std::printf("%-17s %-18s %4d %14.3f %10.4f %8.1f%% %8s %9.1f\n", w.name.c_str(), c.c_str(), t,
                    pss[{c, t}] / 1e6, jr["tau_per_s"].get<double>(), 100 * jr["spread"].get<double>(), ratio_s,
                    jr["peak_rss_kb"].get<double>() / 1024.0);
      }
    for (const auto& c : codes)
      if (jw["results"].contains(c) && jw["results"][c].contains("speedup_1_to_" + std::to_string(max_threads)))
        std::printf("%-17s %-18s speed-up 1 -> %d: %.2fx\n", w.name.c_str(), c.c_str(), max_threads,
                    jw["results"][c]["speedup_1_to_" + std::to_string(max_threads)].get<double>());
    if (pss.count({"chutelab", max_threads}) && pss.count({obs_code, max_threads})) {
      const double cost = 1.0 - pss[{obs_code, max_threads}] / pss[{"chutelab", max_threads}];
      jw["observer_cost_fraction"] = cost;
      std::printf("%-17s observers of the default scene cost %.1f%% of run time\n", w.name.c_str(), 100 * cost);
    }
    // Same physics: kinetic energy of the first repeat at 1 thread/process, against LAMMPS.
    auto first_ok = [&](const std::string& c, int t) -> const TimedRun* {
      const auto it = runs.find({w.name, c, t});
      if (it == runs.end()) return nullptr;
      for (const auto& r : it->second)
        if (r.ok) return &r;
      return nullptr;
    };
    const int t0 = a.threads.front();
    if (const TimedRun* ref = first_ok("lammps", t0)) {
      for (const auto& c : {std::string("chutelab"), std::string("liggghts")})
        if (const TimedRun* r = first_ok(c, t0)) {
          const json k = ke_compare(*r, *ref);
          jw["ke_check"][c + "_vs_lammps"] = k;
          std::printf("%-17s KE check %s vs LAMMPS: max relative difference %.3g over %lld steps\n", w.name.c_str(),
                      c.c_str(), k["max_rel_diff"].get<double>(), static_cast<long long>(k["last_step"].get<std::int64_t>()));
        }
    }
    if (const TimedRun* r1 = first_ok("chutelab", t0))
      if (const TimedRun* r2 = first_ok("chutelab", max_threads); r2 && max_threads != t0)
        jw["ke_check"]["chutelab_threads"] = ke_compare(*r2, *r1);
    out["workloads"][w.name] = jw;
  }
  out["total_wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  {
    const std::string tmp = a.out + ".tmp";
    std::ofstream f(tmp);
    f << out.dump(2) << "\n";
    f.close();
    if (!f || std::rename(tmp.c_str(), a.out.c_str()) != 0) {
      std::fprintf(stderr, "error: cannot write %s\n", a.out.c_str());
      return 1;
    }
  }
  std::printf("\nwrote %s (%.0f s in all; logs in %s)\n", a.out.c_str(), out["total_wall_s"].get<double>(), work.c_str());
  return 0;
}

}  // namespace

std::string bench_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    for (const fs::path& p : {exe.parent_path() / "../bench", exe.parent_path() / "../share/chutelab/bench"})
      if (fs::exists(p / "lammps.in")) return fs::canonical(p).string();
  return std::string(CHUTELAB_SOURCE_DIR) + "/bench";
}

void add_bench_commands(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  auto* b = app.add_subcommand("bench", "Benchmark ChuteLab against LAMMPS and LIGGGHTS (writes bench.json)");
  b->add_flag("--quick", a->quick, "One short repeat of each run (finishes within minutes)");
  b->add_option("--out,-o", a->out, "Result file (default bench.json)");
  b->add_option("--codes", a->codes, "Codes to run (chutelab lammps liggghts)")->delimiter(',');
  b->add_option("--workloads", a->workloads, "Workloads (lammps_chute paper_h20_k0_100 paper_h20_k0)")->delimiter(',');
  b->add_option("--threads,-j", a->threads, "Thread / process counts (default 1,2)")->delimiter(',')->check(CLI::Range(1, 1024));
  b->add_option("--repeats", a->repeats, "Repeats of every run (default 3, 1 with --quick)")->check(CLI::Range(1, 100));
  b->add_option("--steps-scale", a->steps_scale, "Multiply the timed steps of every run")->check(CLI::Range(0.01, 100.0));
  b->add_option("--peer-skin", a->peer_skin, "Neighbour skin of LAMMPS/LIGGGHTS (default: ChuteLab's)")->check(CLI::Range(0.0, 2.0));
  b->add_option("--cache-dir", a->cache_dir, "Where the workload states are cached (default ~/.cache/chutelab/bench)");
  b->add_option("--work-dir", a->work_dir, "Where run logs go (default /tmp/chutelab-bench)");
  b->add_option("--timeout", a->timeout_s, "Longest single run, seconds")->check(CLI::Range(1.0, 1e5));
  b->add_flag("--no-install", a->no_install, "Do not apt-get install missing peers (skip them)");
  b->add_flag("!--no-observers", a->observers, "Skip measuring the default observers' cost");
  b->callback([a] { std::exit(bench(*a)); });

  auto w = std::make_shared<WorkerArgs>();
  auto* wk = app.add_subcommand("bench-worker", "Internal: ChuteLab's timed side of the benchmark");
  wk->group("");  // hidden
  wk->add_option("scene", w->scene)->required()->check(CLI::ExistingFile);
  wk->add_option("--steps", w->steps)->check(CLI::Range(std::int64_t(1), std::int64_t(1) << 40));
  wk->add_option("--ke-every", w->ke_every)->check(CLI::Range(std::int64_t(1), std::int64_t(1) << 40));
  wk->add_option("--threads", w->threads)->check(CLI::Range(1, 1024));
  wk->add_option("--json", w->json)->required();
  wk->add_flag("--observers", w->observers);
  wk->callback([w] { std::exit(bench_worker(*w)); });
}

}  // namespace chute
