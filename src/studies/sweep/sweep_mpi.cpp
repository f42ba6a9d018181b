#include "studies/sweep/sweep_mpi.hpp"

#include <sched.h>

#include <cstdlib>
#include <deque>
#include <string>
#include <thread>

#ifdef CHUTELAB_HAVE_MPI
// The C API only (the C++ bindings would need libmpi_cxx).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace chute {

namespace {
#ifdef CHUTELAB_HAVE_MPI
constexpr int kTagResult = 1;  // worker → 0: JSON {index, result}; index -1 = "ready"
constexpr int kTagTask = 2;    // 0 → worker: {index, action}; index -1 = "no more work"
constexpr int kTagStop = 3;    // 0 → worker: stop the running point (the sweep was interrupted)

void send_task(int rank, long index, int action) {
  long msg[2] = {index, action};
  MPI_Send(msg, 2, MPI_LONG, rank, kTagTask, MPI_COMM_WORLD);
}

void send_result(long index, const PointResult& r) {
  const std::string text = nlohmann::json{{"index", index}, {"result", r.to_json()}}.dump();
  MPI_Send(text.data(), int(text.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
}

nlohmann::json recv_json(const MPI_Status& probe) {
  int n = 0;
  MPI_Get_count(&probe, MPI_CHAR, &n);
  std::string buf(std::size_t(n), '\0');
  MPI_Recv(buf.data(), n, MPI_CHAR, probe.MPI_SOURCE, probe.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return nlohmann::json::parse(buf);
}

std::string where_am_i() {
  int rank = 0, len = 0;
  char host[MPI_MAX_PROCESSOR_NAME] = {};
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Get_processor_name(host, &len);
  return "rank " + std::to_string(rank) + " on " + std::string(host, std::size_t(len));
}

bool stop_message_waiting() {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(0, kTagStop, MPI_COMM_WORLD, &flag, &st);
  if (flag) MPI_Recv(nullptr, 0, MPI_CHAR, 0, kTagStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return flag != 0;
}
#endif
}  // namespace

bool mpi_built() {
#ifdef CHUTELAB_HAVE_MPI
  return true;
#else
  return false;
#endif
}

bool launched_by_mpi() {
  if (!mpi_built()) return false;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (const char* e = std::getenv(v); e && *e) return true;
  return false;
}

MpiSession::MpiSession() {
#ifdef CHUTELAB_HAVE_MPI
  if (!launched_by_mpi()) return;
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  active_ = true;
#endif
}

MpiSession::~MpiSession() {
#ifdef CHUTELAB_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
}

int usable_cores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

int ranks_on_this_host() {
  if (const char* e = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE"); e && *e) return std::max(1, std::atoi(e));
  return 1;
}

void mpi_coordinate(const SweepSpec& s, const std::vector<PointPlan>& plans, const ExecOptions& o,
                    std::vector<PointResult>& results, const PointDone& done, int world_size) {
#ifdef CHUTELAB_HAVE_MPI
  std::deque<std::size_t> pending;
  for (std::size_t i = 0; i < plans.size(); ++i)
    if (plans[i].action == PointAction::Run || plans[i].action == PointAction::Resume) pending.push_back(i);
  ProcessPool own(s, o, 1);  // rank 0 runs points too, one at a time like every rank
  std::vector<bool> busy(std::size_t(world_size), false);
  int workers = world_size - 1;
  bool stop_sent = false;
  while (workers > 0 || own.running() > 0) {
    bool idle = true;
    const bool stopping = stop_requested();
    if (!stopping && own.has_room() && !pending.empty()) {
      const std::size_t i = pending.front();
      pending.pop_front();
      idle = false;
      try {
        own.start(i, plans[i].action);
      } catch (const std::exception& e) {
        results[i].status = "failed";
        results[i].error = e.what();
        done(i);
      }
    }
    for (auto& [i, r] : own.reap()) {
      results[i] = r;
      results[i].where = where_am_i();
      done(i);
      idle = false;
    }
    if (stopping && !stop_sent) {  // interrupt the points running on the other ranks
      for (int w = 1; w < world_size; ++w)
        if (busy[std::size_t(w)]) MPI_Send(nullptr, 0, MPI_CHAR, w, kTagStop, MPI_COMM_WORLD);
      stop_sent = true;
    }
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      idle = false;
      const nlohmann::json msg = recv_json(st);
      const long index = msg["index"].get<long>();
      if (index >= 0) {
        results[std::size_t(index)] = PointResult::from_json(msg["result"]);
        done(std::size_t(index));
      }
      const int w = st.MPI_SOURCE;
      if (!stop_requested() && !pending.empty()) {
        send_task(w, long(pending.front()), int(plans[pending.front()].action));
        pending.pop_front();
        busy[std::size_t(w)] = true;
      } else {
        send_task(w, -1, 0);
        busy[std::size_t(w)] = false;
        --workers;
      }
    }
    if (idle) sleep_briefly();
  }
#else
  (void)s, (void)plans, (void)o, (void)results, (void)done, (void)world_size;
#endif
}

void mpi_release_workers(int world_size) {
#ifdef CHUTELAB_HAVE_MPI
  for (int released = 0; released < world_size - 1; ++released) {
    MPI_Status st;
    MPI_Probe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &st);
    recv_json(st);  // its "ready"
    send_task(st.MPI_SOURCE, -1, 0);
  }
#else
  (void)world_size;
#endif
}

void mpi_work(const SweepSpec& s, const ExecOptions& o) {
#ifdef CHUTELAB_HAVE_MPI
  send_result(-1, PointResult{});  // ready
  for (;;) {
    long task[2];
    MPI_Recv(task, 2, MPI_LONG, 0, kTagTask, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (task[0] < 0) break;
    const auto index = std::size_t(task[0]);
    PointResult result;
    if (!stop_requested()) {
      ProcessPool pool(s, o, 1);
      try {
        pool.start(index, PointAction(task[1]));
      } catch (const std::exception& e) {
        result.status = "failed";
        result.error = e.what();
      }
      while (pool.running() > 0) {
        if (stop_message_waiting()) pool.terminate_all();
        for (auto& [i, r] : pool.reap()) result = r;
        if (pool.running() > 0) sleep_briefly();
      }
    }
    result.where = where_am_i();
    send_result(long(index), result);
  }
  while (stop_message_waiting()) {
  }
#else
  (void)s, (void)o;
#endif
}

}  // namespace chute
