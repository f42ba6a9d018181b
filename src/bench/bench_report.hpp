#pragma once
// The printed tables of `chutelab bench`, from what bench.json holds for a workload: bench_run
// computes the figures, this only prints them (the same numbers as the file).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace chute {

// The header of the per-run table (code, threads, rates, ratios, memory).
void print_rates_header();

// A workload's rows (codes in `shown` order, each thread count), each code's speed-up from one
// to `max_threads`, the output costs and the kinetic-energy checks.
void print_workload(const std::string& name, const nlohmann::json& jw, const std::vector<std::string>& shown,
                    const std::vector<int>& threads, int max_threads, const std::vector<std::string>& codes);

}  // namespace chute
