// The benchmark study: ChuteLab against LAMMPS and LIGGGHTS on the same workloads, from the same
// state, alternating codes, at 1 and 2 threads/processes; prints the table and writes bench.json.
// See docs/performance.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "bench/bench_run.hpp"
#include "bench/bench_peers.hpp"
#include "bench/bench_report.hpp"
#include "bench/core_handover.hpp"
#include "bench/bench_worker.hpp"
#include "bench/bench_workloads.hpp"
#include "io/output_file.hpp"
#include "measure/json_number.hpp"
#include "run/install_paths.hpp"

namespace chute {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Machine {
  std::string cpu;
  int logical = 0, physical = 0;
  int family = -1, model = -1;  // /proc/cpuinfo "cpu family" and "model": which chip the figures come from
  bool avx512 = false;          // avx512f among the flags (the packed touch test and neighbour scan)
};

Machine machine() {
  Machine m;
  std::ifstream f("/proc/cpuinfo");
  std::set<std::pair<std::string, std::string>> cores;
  std::string phys;
  for (std::string line; std::getline(f, line);) {
    auto val = [&] { const auto c = line.find(':'); return c == std::string::npos ? "" : line.substr(c + 2); };
    if (line.rfind("model name", 0) == 0 && m.cpu.empty()) m.cpu = val();
    if (line.rfind("cpu family", 0) == 0 && m.family < 0) m.family = std::atoi(val().c_str());
    if (line.rfind("model\t", 0) == 0 && m.model < 0) m.model = std::atoi(val().c_str());
    if (line.rfind("flags", 0) == 0 && line.find(" avx512f") != std::string::npos) m.avx512 = true;
    if (line.rfind("physical id", 0) == 0) phys = val();
    if (line.rfind("core id", 0) == 0) cores.emplace(phys, val());
    if (line.rfind("processor", 0) == 0) ++m.logical;
  }
  m.physical = cores.empty() ? m.logical : static_cast<int>(cores.size());
  return m;
}

// The 1-minute load average: on a shared machine the timings mean little without it.
double load_average() {
  std::ifstream f("/proc/loadavg");
  double l = -1;
  f >> l;
  return l;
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
json ke_compare(const TimedRun& a, const TimedRun& ref, std::int64_t up_to) {
  std::map<std::int64_t, double> r(ref.ke.begin(), ref.ke.end());
  double worst = 0, last = 0;
  std::int64_t last_step = -1, n = 0;
  for (auto [s, k] : a.ke) {
    if (s > up_to) break;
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

// Median and range of one figure over the repeats (a ratio: of runs of the same repeat, which
// ran next to each other).
struct Spread {
  double median = 0, min = 0, max = 0;
  int n = 0;
  std::vector<double> values;  // per repeat, in repeat order
  double rel() const { return median > 0 ? (max - min) / median : 0.0; }
  json to_json() const {
    return {{"median", median}, {"min", min}, {"max", max}, {"spread", rel()}, {"repeats", n}, {"per_repeat", values}};
  }
  std::string text() const {
    if (n == 0) return "-";
    char b[64];
    std::snprintf(b, sizeof b, "%.2fx [%.2f-%.2f]", median, min, max);
    return b;
  }
};

Spread spread_of(const std::vector<double>& v) {
  Spread s;
  if (v.empty()) return s;
  s.median = median(v);
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  s.n = static_cast<int>(v.size());
  s.values = v;
  return s;
}

// One `chutelab bench`: its settings, the codes found, the workloads' states and the timed runs.
struct BenchStudy {
  explicit BenchStudy(const BenchArgs& args) : a(args) {}
  int run();
  bool select_codes();       // false: an unknown code
  bool prepare_workloads();  // false: none selected
  void calibrate();          // the steps of every run, from a short pilot run of each
  void time_runs();          // repeat { hand-over probe, workload { threads { codes, rotated } } }
  std::vector<CoreHandover> handovers;  // one per repeat, measured just before its runs
  json handover_json() const;
  TimedRun timed_run(const BenchWorkload& w, const std::string& c, int t, std::int64_t nsteps, const std::string& tag);
  double rate(const TimedRun& r) const { return r.ok ? double(r.grains) * double(r.steps) / r.wall_s : 0.0; }
  json workload_results(const BenchWorkload& w);  // and its rows of the table (bench_report.hpp)
  json workload_header(const BenchWorkload& w);
  std::vector<std::string> shown_codes(const BenchWorkload& w) const;
  json rates_of(const BenchWorkload& w, const std::vector<TimedRun>& rs, bool chutelab) const;
  json results_of(const BenchWorkload& w) const;
  void add_output_cost(const BenchWorkload& w, json& jw) const;
  json ke_checks(const BenchWorkload& w) const;
  json workload_summary(const BenchWorkload& w);  // the ratios per repeat, with their spread

  static void log(const std::string& m) {
    std::printf("%s\n", m.c_str());
    std::fflush(stdout);
  }

  const BenchArgs& a;
  int repeats = 1, max_threads = 1;
  std::string cache, work, bdir;
  std::map<std::string, Peer> peers;
  json skipped = json::object();
  std::vector<std::string> codes;
  std::vector<BenchWorkload> ws;
  std::map<std::string, std::string> data, scene_file;
  std::map<std::string, BenchPhysics> phys;
  std::map<std::string, std::int64_t> steps;  // the workload's default (and --quick) steps
  std::map<Key, std::int64_t> run_steps;      // calibrated: each run lasts min_seconds or more
  std::map<Key, std::vector<TimedRun>> runs;
  json pilots = json::object();
  int short_runs = 0;  // timed runs below min_seconds (each lengthens the later repeats)
  const std::string obs_code = "chutelab+observers";
  // Output cost, on top of the observers: VTU files and PNG pictures, measured separately.
  const std::string vtu_code = "chutelab+vtu", png_code = "chutelab+png";
  int cost_threads = 1;  // the first thread count: one thread, the steadiest timings when cores are shared
  const std::string obs_workload = "paper_h20_k0_100";
};

bool BenchStudy::select_codes() {
  for (const auto& c : a.codes) {
    if (c == "chutelab") {
      codes.push_back(c);
      continue;
    }
    if (c != "lammps" && c != "liggghts") {
      std::fprintf(stderr, "error: unknown code '%s' (allowed: chutelab, lammps, liggghts)\n", c.c_str());
      return false;
    }
    Peer p = find_peer(c);
    if (!p.available()) {
      if (a.codes_given) {  // asked for by name: nothing is timed without it (exit 2)
        std::fprintf(stderr, "error: --codes %s: %s\n", c.c_str(), p.note.c_str());
        return false;
      }
      log("skipping " + c + ": " + p.note);
      skipped[c] = p.note;
      continue;
    }
    log(c + ": " + p.binary + " (Debian " + p.version + ")");
    peers[c] = p;
    codes.push_back(c);
  }

  return true;
}

bool BenchStudy::prepare_workloads() {
  const auto all = bench_workloads();
  for (const auto& w : all)
    if (a.workloads.empty() || std::count(a.workloads.begin(), a.workloads.end(), w.name)) ws.push_back(w);
  if (ws.empty()) {
    std::fprintf(stderr, "error: no workload selected (known: lammps_chute, paper_h20_k0_100, paper_h20_k0)\n");
    return false;
  }
  for (const auto& w : ws) {
    data[w.name] = prepare_workload_state(w, all, cache, 1, log);  // 1 thread: robust on a busy machine
    phys[w.name] = bench_physics(w, data[w.name]);
    if (a.peer_skin > 0) phys[w.name].skin = a.peer_skin;
    steps[w.name] = std::max<std::int64_t>(
        w.ke_every, std::llround(double(a.quick ? w.quick_steps : w.steps) * a.steps_scale / w.ke_every) * w.ke_every);
    scene_file[w.name] = (fs::path(work) / (w.name + ".toml")).string();
    // The workload's own TOML with initial_state in front (a top-level key precedes the tables).
    write_text_atomic(scene_file[w.name], "initial_state = \"" + data[w.name] + "\"\n" + w.scene);
  }

  return true;
}

TimedRun BenchStudy::timed_run(const BenchWorkload& w, const std::string& c, int t, std::int64_t nsteps,
                               const std::string& tag) {
  if (c.rfind("chutelab", 0) == 0) {
    const BenchOutput o = c == obs_code   ? BenchOutput::Observers
                          : c == vtu_code ? BenchOutput::Vtu
                          : c == png_code ? BenchOutput::Png
                                          : BenchOutput::None;
    return run_chutelab(scene_file[w.name], nsteps, w.ke_every, t, o, work, tag, a.timeout_s, a.omp_wait_policy,
                        a.output_frames);
  }
  return run_peer(peers[c], bdir + "/" + c + ".in", phys[w.name], data[w.name], nsteps, w.ke_every, t, work, tag,
                  a.timeout_s, a.mpi_args);
}

// A pilot run of the workload's default length per code and thread count gives its speed; the
// timed runs then last min_seconds or a little more (never fewer steps than the default). The
// output-cost runs take ChuteLab's steps, so that their extra time is the output's.
void BenchStudy::calibrate() {
  for (const auto& w : ws)
    for (int t : a.threads)
      for (const auto& c : codes) {
        std::int64_t n = steps[w.name];
        if (!a.quick && a.min_seconds > 0) {
          const TimedRun r = timed_run(w, c, t, n, w.name + "-" + c + "-" + std::to_string(t) + "-pilot");
          if (r.ok && r.wall_s > 0) {
            const double want = 1.05 * a.min_seconds / r.wall_s * double(r.steps);
            n = std::max(n, static_cast<std::int64_t>(std::ceil(want / double(w.ke_every))) * w.ke_every);
          }
          pilots[w.name][c][std::to_string(t)] = {{"ok", r.ok}, {"steps", r.steps}, {"wall_s", r.wall_s}};
          char line[200];
          std::snprintf(line, sizeof line, "  pilot %-17s %-9s %d thr/proc: %.2f s for %lld steps -> %lld steps per run",
                        w.name.c_str(), c.c_str(), t, r.wall_s, static_cast<long long>(r.steps), static_cast<long long>(n));
          log(line);
        }
        run_steps[{w.name, c, t}] = n;
      }
}

void BenchStudy::time_runs() {
  for (int rep = 0; rep < repeats; ++rep) {
    handovers.push_back(measure_core_handover());
    const CoreHandover& h = handovers.back();
    if (h.cpu_a >= 0) {
      char line[200];
      std::snprintf(line, sizeof line, "  [%d/%d] core hand-over (CPUs %d, %d): %.0f ns [%.0f-%.0f]%s", rep + 1, repeats,
                    h.cpu_a, h.cpu_b, h.ns, h.min_ns, h.max_ns, h.timed_out ? " (a round timed out: busy machine)" : "");
      log(line);
    }
    for (const auto& w : ws)
      for (int t : a.threads) {
        std::vector<std::string> order = codes;
        if (a.observers && t == cost_threads && w.name == obs_workload && std::count(codes.begin(), codes.end(), "chutelab"))
          order.insert(order.end(), {obs_code, vtu_code, png_code});
        std::rotate(order.begin(), order.begin() + (rep + t) % order.size(), order.end());
        for (const auto& c : order) {
          const std::string tag = w.name + "-" + c + "-" + std::to_string(t) + "-r" + std::to_string(rep + 1);
          const std::string base = c.rfind("chutelab", 0) == 0 ? "chutelab" : c;
          // The host may move the vCPUs between repeats and within one: a run on several cores
          // is dated by a probe of its own (~50 ms), just before it.
          const double ho = t > 1 ? measure_core_handover().ns : NAN;
          TimedRun r = timed_run(w, c, t, run_steps[{w.name, base, t}], tag);
          r.handover_ns = ho;
          char line[300], probe[40] = "";
          if (std::isfinite(ho)) std::snprintf(probe, sizeof probe, "  (hand-over %.0f ns)", ho);
          if (r.ok)
            std::snprintf(line, sizeof line, "  [%d/%d] %-17s %-18s %d thr/proc: %7.2f s  %7.3f M particle-steps/s%s",
                          rep + 1, repeats, w.name.c_str(), c.c_str(), t, r.wall_s, rate(r) / 1e6, probe);
          else
            std::snprintf(line, sizeof line, "  [%d/%d] %-17s %-18s %d thr/proc: FAILED (%s; log %s)", rep + 1, repeats,
                          w.name.c_str(), c.c_str(), t, r.error.c_str(), r.log_file.c_str());
          log(line);
          // A pilot slowed by something else leaves runs short: the later repeats get the steps
          // that take min_seconds at this run's speed (the figures are rates, so repeats of
          // different lengths compare).
          std::int64_t& n = run_steps[{w.name, base, t}];
          if (r.ok && !a.quick && a.min_seconds > 0 && r.wall_s < a.min_seconds && c == base) {
            n = std::max(n, static_cast<std::int64_t>(std::ceil(1.05 * a.min_seconds / r.wall_s * double(r.steps) /
                                                                double(w.ke_every))) * w.ke_every);
            ++short_runs;
          }
          runs[{w.name, c, t}].push_back(r);
        }
      }
  }
}

json BenchStudy::handover_json() const {
  json per = json::array(), lo = json::array(), hi = json::array();
  int timed_out = 0, a_cpu = -1, b_cpu = -1;
  for (const auto& h : handovers) {
    per.push_back(json_out::num(h.ns));
    lo.push_back(json_out::num(h.min_ns));
    hi.push_back(json_out::num(h.max_ns));
    timed_out += h.timed_out;
    a_cpu = h.cpu_a;
    b_cpu = h.cpu_b;
  }
  return {{"unit", "ns per one-way hand-over of a cache line between two threads (median of 5 rounds)"},
          {"cpus", {a_cpu, b_cpu}}, {"per_repeat", per}, {"min", lo}, {"max", hi}, {"rounds_timed_out", timed_out}};
}

// Per workload: ChuteLab against LAMMPS on one core, each code's speed-up from 1 to the most
// threads/processes, and ChuteLab against LAMMPS there, each from the runs of one repeat (which
// ran next to each other), as median and range over the repeats.
json BenchStudy::workload_summary(const BenchWorkload& w) {
  const int lo = a.threads.front(), hi = max_threads;
  auto per_repeat = [&](const std::string& c1, int t1, const std::string& c2, int t2) {
    std::vector<double> v;
    const auto i1 = runs.find({w.name, c1, t1}), i2 = runs.find({w.name, c2, t2});
    if (i1 == runs.end() || i2 == runs.end()) return v;
    for (std::size_t k = 0; k < std::min(i1->second.size(), i2->second.size()); ++k) {
      const double r1 = rate(i1->second[k]), r2 = rate(i2->second[k]);
      if (r1 > 0 && r2 > 0) v.push_back(r1 / r2);
    }
    return v;
  };
  const std::string N = std::to_string(hi);
  const Spread per_core = spread_of(per_repeat("chutelab", lo, "lammps", lo));
  const Spread up_c = spread_of(per_repeat("chutelab", hi, "chutelab", lo));
  const Spread up_l = spread_of(per_repeat("lammps", hi, "lammps", lo));
  const Spread at_n = spread_of(per_repeat("chutelab", hi, "lammps", hi));
  json j;
  j["chutelab_vs_lammps_" + std::to_string(lo)] = per_core.to_json();
  if (hi != lo) {
    j["chutelab_speedup_" + std::to_string(lo) + "_to_" + N] = up_c.to_json();
    j["lammps_speedup_" + std::to_string(lo) + "_to_" + N] = up_l.to_json();
    j["chutelab_vs_lammps_" + N] = at_n.to_json();
  }
  double shortest = 1e300;
  for (const auto& [k, v] : runs)
    if (std::get<0>(k) == w.name)
      for (const auto& r : v)
        if (r.ok) shortest = std::min(shortest, r.wall_s);
  j["shortest_run_s"] = shortest < 1e300 ? shortest : 0.0;
  std::printf("%-17s %-24s %-24s %-24s %-24s %6.1f s\n", w.name.c_str(), per_core.text().c_str(),
              hi != lo ? up_c.text().c_str() : "-", hi != lo ? up_l.text().c_str() : "-",
              hi != lo ? at_n.text().c_str() : "-", j["shortest_run_s"].get<double>());
  return j;
}

// The workload's definition as bench.json records it.
json BenchStudy::workload_header(const BenchWorkload& w) {
  json jw;
  jw["title"] = w.title;
  jw["data_file"] = data[w.name];
  jw["grains"] = phys[w.name].grains;
  jw["frozen"] = phys[w.name].frozen;
  for (const auto& c : codes)
    for (int t : a.threads) jw["steps_per_run"][c][std::to_string(t)] = run_steps[{w.name, c, t}];
  const BenchPhysics& ph = phys[w.name];
  jw["physics"] = {{"k_n", ph.k_n}, {"k_t", ph.k_t}, {"gamma_n_per_mass", ph.gamma_n}, {"gamma_t", ph.gamma_t},
                   {"mu", ph.mu}, {"dt", ph.dt}, {"theta_deg", ph.theta_deg}, {"peer_skin", ph.skin}};
  return jw;
}

// The codes of the table: the peers, then the output-cost runs that ran.
std::vector<std::string> BenchStudy::shown_codes(const BenchWorkload& w) const {
  std::vector<std::string> shown = codes;
  for (const auto& c : {obs_code, vtu_code, png_code})
    if (runs.count({w.name, c, cost_threads})) shown.push_back(c);
  return shown;
}

// One code's runs at one thread count: medians of rate, time, memory over the repeats (and,
// for ChuteLab, of its engine's bytes and resident memory added per grain).
json BenchStudy::rates_of(const BenchWorkload& w, const std::vector<TimedRun>& rs, bool chutelab) const {
  std::vector<double> walls, cpus, rss, growth, ebytes;
  json probes = json::array();  // per repeat, failed runs included (the list lines up with repeats)
  for (const auto& r : rs) probes.push_back(json_out::num(r.handover_ns));
  std::int64_t grains = 0, nsteps = 0, frames = 0;
  for (const auto& r : rs)
    if (r.ok) {
      walls.push_back(r.wall_s);
      if (r.cpu_s > 0) cpus.push_back(r.cpu_s);
      rss.push_back(double(r.peak_rss_kb));
      growth.push_back(r.rss_growth_kb);
      ebytes.push_back(r.engine_bytes);
      grains = r.grains;
      nsteps = r.steps;
      frames = r.frames;
    }
  if (walls.empty()) return nullptr;
  const Spread wall = spread_of(walls);
  const double wm = wall.median, work = double(grains) * double(nsteps);
  json jr = {{"particle_steps_per_s", work / wm}, {"tau_per_s", double(nsteps) * phys.at(w.name).dt / wm},
             {"wall_s", walls}, {"median_wall_s", wm}, {"spread", wall.rel()}, {"peak_rss_kb", median(rss)},
             {"grains", grains}, {"steps", nsteps}};
  if (frames > 0) jr["frames"] = frames;
  if (std::any_of(rs.begin(), rs.end(), [](const TimedRun& r) { return std::isfinite(r.handover_ns); }))
    jr["core_handover_ns"] = probes;
  if (!cpus.empty()) {
    jr["cpu_s"] = cpus;
    jr["particle_steps_per_cpu_s"] = work / median(cpus);
  }
  if (chutelab) {
    jr["engine_bytes_per_grain"] = median(ebytes) / double(grains);
    jr["rss_growth_bytes_per_grain"] = median(growth) * 1024.0 / double(grains);
  }
  return jr;
}

// Per code and thread count: the rates, then the ratios to LAMMPS at the same count and the
// speed-up from one to the most threads.
json BenchStudy::results_of(const BenchWorkload& w) const {
  json res = json::object();
  for (const auto& c : shown_codes(w))
    for (int t : a.threads) {
      const auto it = runs.find({w.name, c, t});
      if (it == runs.end()) continue;
      json jr = rates_of(w, it->second, c.rfind("chutelab", 0) == 0);
      if (!jr.is_null()) res[c][std::to_string(t)] = jr;
    }
  auto rate_at = [&](const std::string& c, int t, const char* what) {
    const std::string ts = std::to_string(t);
    return res.contains(c) && res[c].contains(ts) && res[c][ts].contains(what) ? res[c][ts][what].get<double>() : 0.0;
  };
  for (auto& [c, per_t] : res.items())
    for (int t : a.threads) {
      const std::string ts = std::to_string(t);
      if (!per_t.contains(ts)) continue;
      json& jr = per_t[ts];
      if (const double l = rate_at("lammps", t, "particle_steps_per_s"); l > 0)
        jr["ratio_to_lammps"] = jr["particle_steps_per_s"].get<double>() / l;
      if (const double l = rate_at("lammps", t, "particle_steps_per_cpu_s"); l > 0 && jr.contains("particle_steps_per_cpu_s"))
        jr["cpu_ratio_to_lammps"] = jr["particle_steps_per_cpu_s"].get<double>() / l;
      if (t == max_threads && max_threads > 1)
        if (const double one = rate_at(c, 1, "particle_steps_per_s"); one > 0)
          per_t["speedup_1_to_" + ts] = jr["particle_steps_per_s"].get<double>() / one;
    }
  return res;
}

// What output costs, on top of the plain step loop: the default scene's observers, and a VTU
// frame or a PNG picture over the observers-only run (from CPU time where every run has it).
void BenchStudy::add_output_cost(const BenchWorkload& w, json& jw) const {
  const json& res = jw["results"];
  const std::string ts = std::to_string(cost_threads);
  auto has = [&](const std::string& c, const char* what) {
    return res.contains(c) && res[c].contains(ts) && res[c][ts].contains(what);
  };
  if (!has("chutelab", "median_wall_s") || !has(obs_code, "median_wall_s")) return;
  const bool cpu = has("chutelab", "cpu_s") && has(obs_code, "cpu_s");
  auto secs = [&](const std::string& c) {
    const json& jr = res[c][ts];
    return cpu ? median(jr["cpu_s"].get<std::vector<double>>()) : jr["median_wall_s"].get<double>();
  };
  const double base = secs("chutelab"), with_obs = secs(obs_code);
  jw["observer_cost_fraction"] = with_obs / base - 1.0;
  jw["output_cost_basis"] = cpu ? "CPU" : "wall";
  jw["output_cost_threads"] = cost_threads;
  for (const auto& c : {vtu_code, png_code}) {
    if (!has(c, "median_wall_s") || (cpu && !has(c, "cpu_s"))) continue;
    const double per = (secs(c) - with_obs) / double(std::max<std::int64_t>(1, res[c][ts].value("frames", std::int64_t(1))));
    const std::string key = c == vtu_code ? "vtu" : "png";
    jw[key + "_s_per_frame"] = per;
    jw[key + "_frame_in_steps"] = per / base * double(run_steps.at({w.name, "chutelab", cost_threads}));
  }
}

// Same physics: the kinetic energy of the first repeat at the first thread count against
// LAMMPS's, and ChuteLab's at the most threads against its own at the first.
json BenchStudy::ke_checks(const BenchWorkload& w) const {
  auto first_ok = [&](const std::string& c, int t) -> const TimedRun* {
    const auto it = runs.find({w.name, c, t});
    if (it == runs.end()) return nullptr;
    for (const auto& r : it->second)
      if (r.ok) return &r;
    return nullptr;
  };
  json k = json::object();
  const int t0 = a.threads.front();
  if (const TimedRun* ref = first_ok("lammps", t0))
    for (const auto& c : {std::string("chutelab"), std::string("liggghts")})
      if (const TimedRun* r = first_ok(c, t0)) k[c + "_vs_lammps"] = ke_compare(*r, *ref, a.ke_check_steps);
  if (const TimedRun* r1 = first_ok("chutelab", t0))
    if (const TimedRun* r2 = first_ok("chutelab", max_threads); r2 && max_threads != t0)
      k["chutelab_threads"] = ke_compare(*r2, *r1, a.ke_check_steps);
  return k;
}

json BenchStudy::workload_results(const BenchWorkload& w) {
  json jw = workload_header(w);
  jw["results"] = results_of(w);
  add_output_cost(w, jw);
  const json k = ke_checks(w);
  if (!k.empty()) jw["ke_check"] = k;
  print_workload(w.name, jw, shown_codes(w), a.threads, max_threads, codes);
  return jw;
}

int BenchStudy::run() {
  const auto t_start = std::chrono::steady_clock::now();
  repeats = a.repeats > 0 ? a.repeats : (a.quick ? 1 : 5);
  cache = a.cache_dir.empty() ? default_cache_dir() + "/bench" : a.cache_dir;
  work = a.work_dir.empty() ? (fs::temp_directory_path() / "chutelab-bench").string() : a.work_dir;
  bdir = bench_dir();
  const Machine mach = machine();
  max_threads = *std::max_element(a.threads.begin(), a.threads.end());
  log("chutelab bench" + std::string(a.quick ? " --quick" : "") + ": " + mach.cpu + " (family " +
      std::to_string(mach.family) + " model " + std::to_string(mach.model) + (mach.avx512 ? ", AVX-512" : ", no AVX-512") +
      "), " + std::to_string(mach.logical) + " logical / " + std::to_string(mach.physical) + " physical cores; " +
      std::to_string(repeats) + " repeat(s); load average " + std::to_string(load_average()));
  const char* quick_note = "--quick is a smoke check: its runs are short and single, its figures are not for comparison";
  if (a.quick) log(quick_note);
  const double load_start = load_average();

  cost_threads = a.threads.front();
  if (!select_codes()) return 2;  // before anything is made: a refused bench leaves no trace
  fs::create_directories(work);
  if (!prepare_workloads()) return 2;
  calibrate();
  time_runs();

  json out;
  out["date"] = now_iso();
  out["quick"] = a.quick;
  out["repeats"] = repeats;
  out["machine"] = {{"cpu_model", mach.cpu}, {"cpu_family", mach.family}, {"cpu_model_number", mach.model},
                    {"avx512", mach.avx512}, {"logical_cores", mach.logical}, {"physical_cores", mach.physical}};
  if (a.quick) out["quick_note"] = quick_note;
  out["pilots"] = pilots;
  out["short_runs"] = short_runs;
  out["versions"] = {{"chutelab", CHUTELAB_VERSION}, {"compiler", __VERSION__}};
  for (auto& [c, p] : peers) out["versions"][c] = p.version;
  out["skipped"] = skipped;
  out["load_average"] = {{"start", load_start}, {"end", load_average()}};
  out["core_handover"] = handover_json();
  out["note"] = "particle-steps count every grain, frozen base included (as LAMMPS counts atoms); "
                "medians over repeats; ratio_to_lammps compares the same number of threads/processes";
  out["settings"] = {{"omp_wait_policy", a.omp_wait_policy}, {"mpi_args", a.mpi_args},
                     {"ke_check_steps", a.ke_check_steps}, {"steps_scale", a.steps_scale},
                     {"min_seconds", a.quick ? 0.0 : a.min_seconds}};
  print_rates_header();
  for (const auto& w : ws) out["workloads"][w.name] = workload_results(w);
  const std::string N = std::to_string(max_threads), lo = std::to_string(a.threads.front());
  std::printf("\nper repeat (runs of one repeat ran next to each other): median [min-max] over %d repeat(s)\n", repeats);
  std::printf("%-17s %-24s %-24s %-24s %-24s %8s\n", "workload", ("ChuteLab/LAMMPS " + lo).c_str(),
              ("ChuteLab " + lo + " -> " + N).c_str(), ("LAMMPS " + lo + " -> " + N).c_str(),
              ("ChuteLab/LAMMPS " + N).c_str(), "shortest");
  for (const auto& w : ws) out["workloads"][w.name]["summary"] = workload_summary(w);
  if (a.quick) std::printf("%s\n", quick_note);
  out["total_wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  try {
    write_text_atomic(a.out, out.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  std::printf("\nload average %.2f at the start, %.2f at the end\n", load_start, out["load_average"]["end"].get<double>());
  std::printf("wrote %s (%.0f s in all; logs in %s)\n", a.out.c_str(), out["total_wall_s"].get<double>(), work.c_str());
  return 0;
}

}  // namespace

int run_bench(const BenchArgs& a) { return BenchStudy(a).run(); }

}  // namespace chute
