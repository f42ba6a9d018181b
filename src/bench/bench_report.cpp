#include "bench/bench_report.hpp"

#include <cstdio>

namespace chute {

using nlohmann::json;

namespace {

// "%.2fx" of a ratio, "-" where there is none.
std::string times(const json& jr, const char* key) {
  if (!jr.contains(key)) return "-";
  char b[16];
  std::snprintf(b, sizeof b, "%.2fx", jr[key].get<double>());
  return b;
}

void print_rows(const std::string& name, const json& res, const std::vector<std::string>& shown,
                const std::vector<int>& threads) {
  for (const auto& c : shown)
    for (int t : threads) {
      const std::string ts = std::to_string(t);
      if (!res.contains(c) || !res[c].contains(ts)) continue;
      const json& jr = res[c][ts];
      char cpu[16] = "-";
      if (jr.contains("particle_steps_per_cpu_s"))
        std::snprintf(cpu, sizeof cpu, "%.3f", jr["particle_steps_per_cpu_s"].get<double>() / 1e6);
      std::printf("%-17s %-18s %4d %14.3f %10.4f %8.1f%% %9s %9.1f %12s %9s\n", name.c_str(), c.c_str(), t,
                  jr["particle_steps_per_s"].get<double>() / 1e6, jr["tau_per_s"].get<double>(),
                  100 * jr["spread"].get<double>(), times(jr, "ratio_to_lammps").c_str(),
                  jr["peak_rss_kb"].get<double>() / 1024.0, cpu, times(jr, "cpu_ratio_to_lammps").c_str());
    }
}

void print_output_cost(const std::string& name, const json& jw) {
  if (!jw.contains("observer_cost_fraction")) return;
  const std::string basis = jw["output_cost_basis"].get<std::string>();
  std::printf("%-17s observers of the default scene (profile sampling etc.) cost %.1f%% (%s time, %d thread)\n",
              name.c_str(), 100 * jw["observer_cost_fraction"].get<double>(), basis.c_str(),
              jw["output_cost_threads"].get<int>());
  for (const auto& [key, what] : {std::pair{"vtu", "VTU frame (grains + contacts)"}, std::pair{"png", "PNG picture"}}) {
    const std::string k = key;
    if (!jw.contains(k + "_s_per_frame")) continue;
    std::printf("%-17s one %s costs %.3f s of %s time (%.0f steps' worth)\n", name.c_str(), what,
                jw[k + "_s_per_frame"].get<double>(), basis.c_str(), jw[k + "_frame_in_steps"].get<double>());
  }
}

}  // namespace

void print_rates_header() {
  std::printf("\n%-17s %-18s %4s %14s %10s %9s %9s %9s %12s %9s\n", "workload", "code", "thr", "M p-steps/s", "tau/s",
              "spread", "vs LAMMPS", "RSS MB", "M p-st/CPU-s", "(vs LMP)");
}

void print_workload(const std::string& name, const json& jw, const std::vector<std::string>& shown,
                    const std::vector<int>& threads, int max_threads, const std::vector<std::string>& codes) {
  const json& res = jw["results"];
  print_rows(name, res, shown, threads);
  const std::string up = "speedup_1_to_" + std::to_string(max_threads);
  for (const auto& c : codes)
    if (res.contains(c) && res[c].contains(up))
      std::printf("%-17s %-18s speed-up 1 -> %d: %.2fx\n", name.c_str(), c.c_str(), max_threads, res[c][up].get<double>());
  print_output_cost(name, jw);
  if (jw.contains("ke_check"))
    for (const auto& c : {std::string("chutelab"), std::string("liggghts")})
      if (jw["ke_check"].contains(c + "_vs_lammps")) {
        const json& k = jw["ke_check"][c + "_vs_lammps"];
        std::printf("%-17s KE check %s vs LAMMPS: max relative difference %.3g over %lld steps\n", name.c_str(),
                    c.c_str(), k["max_rel_diff"].get<double>(), static_cast<long long>(k["last_step"].get<std::int64_t>()));
      }
}

}  // namespace chute
