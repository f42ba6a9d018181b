#include "studies/sweep/sweep_mpi.hpp"

#include <sched.h>

#include <cstdlib>
#include <deque>
#include <string>
#include <thread>

#include "studies/sweep/sweep_chain.hpp"

#ifdef CHUTELAB_HAVE_MPI
// The C API only (the C++ bindings would need libmpi_cxx).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace chute {

namespace {
#ifdef CHUTELAB_HAVE_MPI
constexpr int kTagResult = 1;  // worker → 0: JSON {index, result} per point; index -1 = "ready for a chain"
constexpr int kTagTask = 2;    // 0 → worker: {chain, actions...}; chain -1 = "no more work"
constexpr int kTagStop = 3;    // 0 → worker: stop the running chain (the sweep was interrupted)

// A task: {chain, the plan action of each of its points in run order}; {-1}: no more work.
void send_task(int rank, const std::vector<long>& task) {
  MPI_Send(task.data(), int(task.size()), MPI_LONG, rank, kTagTask, MPI_COMM_WORLD);
}

std::vector<long> recv_task() {
  MPI_Status st;
  MPI_Probe(0, kTagTask, MPI_COMM_WORLD, &st);
  int n = 0;
  MPI_Get_count(&st, MPI_LONG, &n);
  std::vector<long> task(std::size_t(std::max(n, 1)), -1);
  MPI_Recv(task.data(), n, MPI_LONG, 0, kTagTask, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return task;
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
  // The unit handed out is a chain (a point of its own without a chain axis): its points run
  // in order on one rank, each from the previous one's final state on that rank's disk.
  const auto chains = chains_of(s);
  std::deque<std::size_t> pending;
  for (std::size_t c : chains_with_work(s, plans)) pending.push_back(c);
  ChainScheduler own(s, plans, o, 1, results, nullptr, [&](std::size_t i) {
    results[i].where = where_am_i();
    done(i);
  });  // rank 0 runs chains too, one at a time like every rank
  std::vector<bool> busy(std::size_t(world_size), false);
  int workers = world_size - 1;
  bool stop_sent = false;
  while (workers > 0 || own.busy()) {
    bool idle = true;
    const bool stopping = stop_requested();
    if (!stopping && own.has_room() && !own.busy() && !pending.empty()) {
      own.add(pending.front());
      pending.pop_front();
      idle = false;
    }
    if (own.poll()) idle = false;
    if (stopping && !stop_sent) {  // interrupt the chains running on the other ranks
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
      if (index >= 0) {  // one point of a chain ended
        results[std::size_t(index)] = PointResult::from_json(msg["result"]);
        done(std::size_t(index));
      } else {  // the rank is ready for a chain
        const int w = st.MPI_SOURCE;
        if (!stop_requested() && !pending.empty()) {
          const std::size_t c = pending.front();
          pending.pop_front();
          std::vector<long> task = {long(c)};
          for (std::size_t p : chains[c]) task.push_back(long(plans[p].action));
          send_task(w, task);
          busy[std::size_t(w)] = true;
        } else {
          send_task(w, {-1});
          busy[std::size_t(w)] = false;
          --workers;
        }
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
    send_task(st.MPI_SOURCE, {-1});
  }
#else
  (void)world_size;
#endif
}

void mpi_work(const SweepSpec& s, const ExecOptions& o) {
#ifdef CHUTELAB_HAVE_MPI
  const auto chains = chains_of(s);
  send_result(-1, PointResult{});  // ready
  for (;;) {
    const std::vector<long> task = recv_task();
    if (task[0] < 0) break;
    const auto c = std::size_t(task[0]);
    // The actions rank 0 planned for this chain; the rest of the sweep is not this rank's.
    std::vector<PointPlan> plans(s.points.size());
    std::vector<PointResult> results(s.points.size());
    for (std::size_t k = 0; k < chains[c].size() && k + 1 < task.size(); ++k) {
      const std::size_t p = chains[c][k];
      plans[p].action = PointAction(task[k + 1]);
      if (plans[p].action == PointAction::Skip) results[p].status = "ok";
      if (plans[p].action == PointAction::Invalid) results[p].status = "invalid";
    }
    if (!stop_requested()) {
      ChainScheduler sched(s, plans, o, 1, results, nullptr, [&](std::size_t i) {
        results[i].where = where_am_i();
        send_result(long(i), results[i]);
      });
      sched.add(c);
      while (sched.busy()) {
        if (stop_message_waiting()) sched.terminate_all();
        if (!sched.poll()) sleep_briefly();
      }
    }
    send_result(-1, PointResult{});  // ready for the next chain
  }
  while (stop_message_waiting()) {
  }
#else
  (void)s, (void)o;
#endif
}

}  // namespace chute
