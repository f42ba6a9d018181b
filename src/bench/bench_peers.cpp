#include "bench/bench_peers.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

extern char** environ;

namespace chute {

namespace fs = std::filesystem;

ProcResult run_process(const std::vector<std::string>& argv, const std::string& log_path, double timeout_s,
                       const std::vector<std::string>& extra_env) {
  ProcResult r;
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) return r;
  if (pid == 0) {
    ::setpgid(0, 0);
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    for (const auto& e : extra_env) ::putenv(const_cast<char*>(e.c_str()));
    ::execvp(args[0], args.data());
    std::fprintf(stderr, "cannot run %s: %s\n", args[0], std::strerror(errno));
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  int status = 0;
  struct rusage ru {};
  for (;;) {
    const pid_t w = ::wait4(pid, &status, WNOHANG, &ru);
    if (w == pid) break;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (el > timeout_s) {
      ::kill(-pid, SIGKILL);
      ::wait4(pid, &status, 0, &ru);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.max_rss_kb = ru.ru_maxrss;
  if (!r.timed_out && WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  return r;
}

std::string command_output(const std::string& cmd) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(::popen((cmd + " 2>/dev/null").c_str(), "r"), &::pclose);
  if (!p) return "";
  std::string out;
  std::array<char, 256> buf{};
  while (std::fgets(buf.data(), buf.size(), p.get())) out += buf.data();
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

namespace {

std::string which(const std::string& bin) {
  const char* path = std::getenv("PATH");
  std::istringstream is(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(is, dir, ':');) {
    const fs::path p = fs::path(dir) / bin;
    if (!dir.empty() && ::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

std::string tail(const std::string& text, std::size_t lines) {
  std::size_t pos = text.size();
  for (std::size_t k = 0; k <= lines && pos > 0; ++k) pos = text.rfind('\n', pos - 1);
  return pos == std::string::npos ? text : text.substr(pos + 1);
}

std::string fmt17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// Thermo lines after the "Step Atoms ..." header, and the "Loop time of T on P procs for N
// steps with M atoms" line (the same in LAMMPS and LIGGGHTS).
void parse_lammps_log(const std::string& text, TimedRun& r) {
  std::istringstream is(text);
  bool in_thermo = false;
  for (std::string line; std::getline(is, line);) {
    if (line.rfind("Step", 0) == 0 || line.find(" Step ") != std::string::npos) {
      in_thermo = line.find("Atoms") != std::string::npos;
      continue;
    }
    if (line.rfind("Loop time of", 0) == 0) {
      double t = 0;
      int procs = 0;
      long long steps = 0, atoms = 0;
      if (std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %lld steps with %lld atoms", &t, &procs,
                      &steps, &atoms) == 4) {
        r.wall_s = t;
        r.steps = steps;
        r.grains = atoms;
      }
      in_thermo = false;
      continue;
    }
    // "97.3% CPU use with 2 MPI tasks x 1 OpenMP threads" (LAMMPS; LIGGGHTS does not say):
    // on a shared machine CPU time is the steadier measure of work.
    if (line.find("% CPU use with") != std::string::npos) {
      double pct = 0;
      int tasks = 0, threads = 0;
      if (std::sscanf(line.c_str(), "%lf%% CPU use with %d MPI tasks x %d OpenMP threads", &pct, &tasks, &threads) == 3)
        r.cpu_s = r.wall_s * pct / 100.0 * tasks * threads;
      continue;
    }
    if (in_thermo) {
      long long step = 0, atoms = 0;
      double ke = 0;
      if (std::sscanf(line.c_str(), "%lld %lld %lf", &step, &atoms, &ke) == 3) r.ke.emplace_back(step, ke);
      else in_thermo = false;
    }
  }
}

}  // namespace

Peer find_peer(const std::string& code) {
  Peer p;
  p.code = code;
  p.package = code;  // Debian: lammps, liggghts
  const std::string bin = code == "lammps" ? "lmp" : "liggghts";
  p.binary = which(bin);
  if (!p.available()) {
    // Never installed from here: a benchmark changing the machine it measures is not wanted,
    // and needs rights it should not have. The user is told what to run.
    p.note = bin + " is not on PATH; install the Debian package " + p.package +
             " (sudo apt-get install --no-install-recommends " + p.package + ")";
    return p;
  }
  p.version = command_output("dpkg-query -W -f='${Version}' " + p.package);
  if (p.version.empty()) p.version = "unknown (not a Debian package)";
  return p;
}

TimedRun run_peer(const Peer& p, const std::string& input_file, const BenchPhysics& ph, const std::string& data,
                  std::int64_t steps, std::int64_t thermo, int procs, const std::string& work_dir,
                  const std::string& tag, double timeout_s, const std::string& mpi_args) {
  TimedRun r;
  r.log_file = (fs::path(work_dir) / (tag + ".log")).string();
  std::vector<std::string> argv;
  if (procs > 1) {
    argv = {"mpirun", "-np", std::to_string(procs)};
    if (::geteuid() == 0) argv.push_back("--allow-run-as-root");
    std::istringstream is(mpi_args);
    for (std::string w; is >> w;) argv.push_back(w);
  }
  const std::vector<std::pair<std::string, std::string>> vars = {
      {"data", data},         {"kn", fmt17(ph.k_n)},       {"kt", fmt17(ph.k_t)},
      {"gn", fmt17(ph.gamma_n)}, {"gt", fmt17(ph.gamma_t)}, {"mu", fmt17(ph.mu)},
      {"dt", fmt17(ph.dt)},   {"theta", fmt17(ph.theta_deg)}, {"skin", fmt17(ph.skin)},
      {"steps", std::to_string(steps)}, {"thermo", std::to_string(thermo)}};
  argv.push_back(p.binary);
  for (const std::string& a : {std::string("-in"), input_file, std::string("-log"), std::string("none")}) argv.push_back(a);
  if (p.code == "lammps") argv.push_back("-nocite");
  for (const auto& [k, v] : vars) {
    argv.push_back("-var");
    argv.push_back(k);
    argv.push_back(v);
  }
  const ProcResult pr = run_process(argv, r.log_file, timeout_s,
                                    {"OMP_NUM_THREADS=1", "OMPI_MCA_btl_vader_single_copy_mechanism=none"});
  r.peak_rss_kb = pr.max_rss_kb;
  const std::string text = slurp(r.log_file);
  parse_lammps_log(text, r);
  if (pr.timed_out) r.error = "timed out after " + std::to_string(int(timeout_s)) + " s";
  else if (pr.exit_code != 0) r.error = "exit code " + std::to_string(pr.exit_code) + ": " + tail(text, 3);
  else if (r.wall_s <= 0 || r.steps != steps) r.error = "no 'Loop time' line in the output: " + tail(text, 3);
  r.ok = r.error.empty();
  return r;
}

TimedRun run_chutelab(const std::string& scene_file, std::int64_t steps, std::int64_t ke_every, int threads,
                      BenchOutput output, const std::string& work_dir, const std::string& tag, double timeout_s,
                      const std::string& omp_wait_policy, int frames) {
  TimedRun r;
  r.log_file = (fs::path(work_dir) / (tag + ".log")).string();
  const std::string json = (fs::path(work_dir) / (tag + ".json")).string();
  std::error_code ec;
  fs::remove(json, ec);
  const std::string exe = fs::read_symlink("/proc/self/exe", ec).string();
  std::vector<std::string> argv = {exe, "bench-worker", scene_file, "--steps", std::to_string(steps),
                                   "--ke-every", std::to_string(ke_every), "--threads", std::to_string(threads),
                                   "--json", json};
  if (output != BenchOutput::None) argv.push_back("--observers");
  if (output == BenchOutput::Vtu) argv.insert(argv.end(), {"--vtu-frames", std::to_string(frames)});
  if (output == BenchOutput::Png) argv.insert(argv.end(), {"--png-frames", std::to_string(frames)});
  std::vector<std::string> env = {"OMP_PROC_BIND=false"};
  if (!omp_wait_policy.empty()) env.push_back("OMP_WAIT_POLICY=" + omp_wait_policy);
  const ProcResult pr = run_process(argv, r.log_file, timeout_s, env);
  r.peak_rss_kb = pr.max_rss_kb;
  if (pr.timed_out) r.error = "timed out after " + std::to_string(int(timeout_s)) + " s";
  else if (pr.exit_code != 0) r.error = "exit code " + std::to_string(pr.exit_code) + ": " + tail(slurp(r.log_file), 3);
  if (!r.error.empty()) return r;
  try {
    const auto j = nlohmann::json::parse(slurp(json));
    r.wall_s = j.at("wall_s").get<double>();
    r.steps = j.at("steps").get<std::int64_t>();
    r.grains = j.at("grains").get<std::int64_t>();
    r.engine_bytes = j.at("engine_bytes").get<double>();
    r.rss_growth_kb = j.at("rss_growth_kb").get<double>();
    r.frames = j.value("frames", std::int64_t(0));
    r.cpu_s = j.value("cpu_s", 0.0);
    for (const auto& e : j.at("ke")) r.ke.emplace_back(e.at(0).get<std::int64_t>(), e.at(1).get<double>());
    r.ok = true;
  } catch (const std::exception& e) {
    r.error = std::string("unreadable worker output: ") + e.what();
  }
  return r;
}

}  // namespace chute
