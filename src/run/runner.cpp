#include "run/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include "chute/incline.hpp"

namespace chute {

double process_cpu_seconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

Runner::Runner(Engine& e, std::vector<Stage> stages, Progress* progress)
    : e_(e), stages_(std::move(stages)), progress_(progress) {
  pos_.stage_start_step = e_.step();
}

double Runner::total_time() const {
  double t = 0;
  for (const auto& s : stages_) t += s.duration;
  return t;
}

Snapshot Runner::snapshot() const {
  const bool in_stage = pos_.stage < stages_.size();
  return Snapshot{e_.view(), pos_.theta_deg, z_base_, in_stage ? stages_[pos_.stage].name : "end",
                  in_stage && stages_[pos_.stage].measure};
}

RunOutcome Runner::run(const std::atomic<bool>* stop) {
  RunOutcome out;
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  const std::int64_t step0 = e_.step();
  const double dt = e_.model().dt;
  const double n = static_cast<double>(e_.grains().size());
  // Simulated time at the end of the protocol (at full durations), for the bar and ETA.
  double t_end = e_.time() - double(e_.step() - pos_.stage_start_step) * dt;
  for (std::size_t k = pos_.stage; k < stages_.size(); ++k) t_end += stages_[k].duration;
  const auto check_steps = std::max<std::int64_t>(1, std::llround(check_dt_ / dt));
  auto pss = [&] {
    const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return w > 0 ? n * double(e_.step() - step0) / w : 0.0;
  };

  // A resumed run starts where its checkpoint was written: not again at that step.
  if (resumed_) last_checkpoint_step_ = e_.step();
  auto checkpoint = [&] {
    if (checkpoint_ && last_checkpoint_step_ != e_.step()) checkpoint_(pos_);
    last_checkpoint_step_ = e_.step();
  };
  for (; pos_.stage < stages_.size(); ++pos_.stage) {
    const Stage& st = stages_[pos_.stage];
    if (!resumed_) {  // a resumed stage has begun: its angle and forces are in the state
      tilt(e_, st.theta_deg);
      pos_.theta_deg = st.theta_deg;
      pos_.stage_start_step = e_.step();
      const Snapshot s = snapshot();
      for (auto* o : observers_) o->stage_begin(s);
    }
    resumed_ = false;
    const std::int64_t end = pos_.stage_start_step + std::llround(st.duration / dt);
    const std::int64_t min_steps = std::llround(st.min_duration / dt);
    std::string why = "duration";
    while (e_.step() < end) {
      if (stop && stop->load()) {
        checkpoint();
        out.interrupted = true;
        break;
      }
      if (checkpoint_steps_ > 0 && e_.step() > 0 && e_.step() % checkpoint_steps_ == 0) checkpoint();
      // Next event: an observer's step, an end-condition check, a checkpoint, a progress
      // tick, or the end. (Where a step loop is cut does not change the trajectory.)
      std::int64_t next = std::min(end, e_.step() + 256);
      if (checkpoint_steps_ > 0) next = std::min(next, (e_.step() / checkpoint_steps_ + 1) * checkpoint_steps_);
      for (auto* o : observers_) {
        const auto iv = o->interval();
        next = std::min(next, (e_.step() / iv + 1) * iv);
      }
      if (st.until != StageEnd::Duration) next = std::min(next, (e_.step() / check_steps + 1) * check_steps);
      bool contacts = false, due = false;
      for (auto* o : observers_)
        if (next % o->interval() == 0) {
          due = true;
          contacts = contacts || o->needs_contacts();
        }
      if (contacts) {
        e_.advance(next - e_.step() - 1);
        e_.advance_recording();
      } else {
        e_.advance(next - e_.step());
      }
      if (due) {
        const Snapshot s = snapshot();
        for (auto* o : observers_)
          if (next % o->interval() == 0) o->observe(s);
      }
      if (st.until != StageEnd::Duration && judge_ && e_.step() % check_steps == 0 &&
          e_.step() - pos_.stage_start_step >= min_steps) {
        const std::string ended = judge_(st, snapshot());
        if (!ended.empty()) {
          why = ended;
          break;
        }
      }
      if (progress_) progress_->update(st.name, e_.time(), t_end, pss());
    }
    if (out.interrupted) break;
    pos_.stage_end.push_back(why);
  }
  out.stage_end = pos_.stage_end;
  if (progress_) {
    progress_->update(pos_.stage < stages_.size() ? stages_[pos_.stage].name : "done", e_.time(), t_end, pss(), true);
    progress_->done();
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.cpu_s = process_cpu_seconds() - cpu0;
  out.particle_steps_per_s = pss();
  return out;
}

}  // namespace chute
