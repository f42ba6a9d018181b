#include "studies/sweep/sweep_exec.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace chute {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxChildren = 1024;        // more runs at once than any machine has cores
constexpr int kPollMs = 20;               // scheduler polling interval
constexpr int kResumeBadInput = 2;        // `run --resume` refused the checkpoint

std::atomic<bool> g_stop{false};
volatile pid_t g_pids[kMaxChildren];      // read by the signal handler

extern "C" void on_stop_signal(int) {
  if (g_stop.exchange(true)) return;  // forward once: a second SIGTERM stops a run without checkpoint
  for (int i = 0; i < kMaxChildren; ++i)
    if (g_pids[i] > 0) ::kill(g_pids[i], SIGTERM);
}

void register_pid(pid_t p) {
  for (int i = 0; i < kMaxChildren; ++i)
    if (g_pids[i] == 0) {
      g_pids[i] = p;
      return;
    }
}
void unregister_pid(pid_t p) {
  for (int i = 0; i < kMaxChildren; ++i)
    if (g_pids[i] == p) g_pids[i] = 0;
}

// The children are plain runs: without the MPI launcher's variables they never take
// themselves for MPI ranks.
// OpenMP threads that wait by spinning are ruinous when a sweep's runs share the cores
// (measured: 2 threads on a loaded 2-core machine, 1 τ of a 3,000-grain flow took 123 s spinning
// and 4 s passive), so runs wait passively unless the user chose otherwise.
std::vector<std::string> child_environment() {
  std::vector<std::string> env;
  bool wait_policy = false;
  for (char** e = environ; e && *e; ++e) {
    const std::string v(*e);
    if (v.rfind("OMPI_", 0) == 0 || v.rfind("PMIX_", 0) == 0 || v.rfind("PMI_", 0) == 0) continue;
    wait_policy = wait_policy || v.rfind("OMP_WAIT_POLICY=", 0) == 0;
    env.push_back(v);
  }
  if (!wait_policy) env.push_back("OMP_WAIT_POLICY=PASSIVE");
  return env;
}

// The last "error: ..." line of a run's log (what the run said went wrong).
std::string last_error_line(const std::string& log) {
  std::ifstream f(log);
  std::string line, err;
  while (std::getline(f, line))
    if (line.rfind("error: ", 0) == 0) err = line.substr(7);
  return err;
}

PointResult result_of(const std::string& run_dir, int wait_status) {
  PointResult r;
  std::string said = last_error_line(run_dir + "/run.log");
  if (WIFSIGNALED(wait_status)) {
    r.exit_code = 128 + WTERMSIG(wait_status);
    if (g_stop.load() && (WTERMSIG(wait_status) == SIGTERM || WTERMSIG(wait_status) == SIGINT)) {
      // Stopped before it could take the signal itself (it had not started stepping).
      r.status = "interrupted";
      r.error = "interrupted before it started (rerun the sweep to run it)";
      return r;
    }
    r.status = "failed";
    r.error = std::string("killed by signal ") + std::to_string(WTERMSIG(wait_status)) + " (" +
              strsignal(WTERMSIG(wait_status)) + ")" + (said.empty() ? "" : ": " + said);
    return r;
  }
  r.exit_code = WEXITSTATUS(wait_status);
  nlohmann::json sum;
  const bool complete = summary_complete(run_dir, &sum);
  if (!complete) {
    std::ifstream f(run_dir + "/summary.json");
    if (f) try {
        sum = nlohmann::json::parse(f);
      } catch (...) {
      }
  }
  if (!sum.is_null()) r.summary = sum;
  if (r.exit_code == 0 && complete) {
    r.status = "ok";
  } else if (r.exit_code == 3) {
    r.status = "interrupted";
    r.error = "interrupted (rerun the sweep to continue)";
  } else {
    r.status = "failed";
    r.error = "exit code " + std::to_string(r.exit_code) + (said.empty() ? "" : ": " + said);
    if (r.exit_code == 0) r.error = "exit code 0 but summary.json is missing or incomplete";
  }
  return r;
}

}  // namespace

nlohmann::json PointResult::to_json() const {
  return {{"status", status}, {"error", error}, {"exit_code", exit_code}, {"reused", reused}, {"summary", summary}, {"where", where}};
}

PointResult PointResult::from_json(const nlohmann::json& j) {
  PointResult r;
  r.status = j.value("status", "failed");
  r.error = j.value("error", "");
  r.exit_code = j.value("exit_code", -1);
  r.reused = j.value("reused", false);
  if (j.contains("summary")) r.summary = j["summary"];
  r.where = j.value("where", "");
  return r;
}

std::vector<PointResult> initial_results(const SweepSpec& s, const std::vector<PointPlan>& plans,
                                         const std::string& out_dir) {
  std::vector<PointResult> res(plans.size());
  for (std::size_t i = 0; i < plans.size(); ++i) {
    if (plans[i].action == PointAction::Invalid) {
      res[i].status = "invalid";
      res[i].error = plans[i].error;
    } else if (plans[i].action == PointAction::Skip) {
      res[i].status = "ok";
      res[i].reused = true;
      res[i].exit_code = 0;
      summary_complete((fs::path(out_dir) / s.points[i].name).string(), &res[i].summary);
    }
  }
  return res;
}

std::vector<std::string> point_command(const SweepSpec& s, std::size_t point, bool resume, const ExecOptions& o) {
  const std::string dir = (fs::path(o.out_dir) / s.points[point].name).string();
  std::vector<std::string> argv = {o.exe, "run"};
  if (resume) {
    // RESUME HOOK: `chutelab run --resume RUN_DIR` continues the newest checkpoint; the scene is
    // the run folder's own (unchanged: the plan checked it).
    argv.insert(argv.end(), {"--resume", dir});
  } else {
    argv.insert(argv.end(), {s.base_scene, "--out", dir, "--force"});
    for (auto& kv : s.points[point].sets) argv.insert(argv.end(), {"--set", kv});
  }
  argv.insert(argv.end(), {"--threads", std::to_string(o.threads_per_run), "--quiet"});
  return argv;
}

ProcessPool::ProcessPool(const SweepSpec& s, ExecOptions o, std::size_t capacity)
    : s_(s), o_(std::move(o)), capacity_(std::min<std::size_t>(std::max<std::size_t>(1, capacity), kMaxChildren)) {}

ProcessPool::~ProcessPool() {
  if (!kids_.empty()) terminate_all();
  for (auto& k : kids_) {
    int st = 0;
    ::waitpid(k.pid, &st, 0);
    unregister_pid(k.pid);
  }
}

void ProcessPool::start(std::size_t point, PointAction action) { spawn(point, action == PointAction::Resume); }

void ProcessPool::spawn(std::size_t point, bool resume) {
  const std::string dir = (fs::path(o_.out_dir) / s_.points[point].name).string();
  fs::create_directories(dir);
  const std::string log = dir + "/run.log";
  // Everything the child needs is prepared here: between fork and exec only async-signal-safe calls.
  const std::vector<std::string> args = point_command(s_, point, resume, o_);
  const std::vector<std::string> env = child_environment();
  std::vector<char*> argv, envp;
  for (auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (resume ? O_APPEND : O_TRUNC), 0644);
  if (fd < 0) throw std::runtime_error("cannot write '" + log + "': " + std::strerror(errno));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd);
    throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // Own process group: a Ctrl-C reaches the sweep, which forwards exactly one SIGTERM.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // the sweep died: checkpoint and stop
    if (::getppid() != parent) ::_exit(3);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    ::execve(argv[0], argv.data(), envp.data());
    const char msg[] = "error: cannot execute the chutelab binary\n";
    (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(fd);
  register_pid(pid);
  kids_.push_back({pid, point, resume});
  if (g_stop.load()) ::kill(pid, SIGTERM);  // a stop raced with the start
}

std::vector<std::pair<std::size_t, PointResult>> ProcessPool::reap() {
  std::vector<std::pair<std::size_t, PointResult>> done;
  for (std::size_t i = 0; i < kids_.size();) {
    int st = 0;
    const pid_t r = ::waitpid(kids_[i].pid, &st, WNOHANG);
    if (r == 0 || (r < 0 && errno == EINTR)) {
      ++i;
      continue;
    }
    const Kid k = kids_[i];
    kids_.erase(kids_.begin() + std::ptrdiff_t(i));
    unregister_pid(k.pid);
    const std::string dir = (fs::path(o_.out_dir) / s_.points[k.point].name).string();
    if (r < 0) {
      PointResult pr;
      pr.status = "failed";
      pr.error = "lost track of the run process";
      done.emplace_back(k.point, pr);
      continue;
    }
    if (k.resume && WIFEXITED(st) && WEXITSTATUS(st) == kResumeBadInput && !g_stop.load()) {
      // The checkpoint was refused (damaged, or written by another version): start afresh.
      std::ofstream(dir + "/run.log", std::ios::app) << "sweep: resume refused; rerunning from scratch\n";
      spawn(k.point, false);
      continue;
    }
    done.emplace_back(k.point, result_of(dir, st));
  }
  return done;
}

void ProcessPool::terminate_all() {
  if (g_stop.exchange(true)) return;  // the signal handler has forwarded its SIGTERM already
  for (auto& k : kids_) ::kill(k.pid, SIGTERM);
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() { return g_stop.load(); }

void sleep_briefly() { std::this_thread::sleep_for(std::chrono::milliseconds(kPollMs)); }

std::string self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("chutelab") : p.string();
}

}  // namespace chute
