// A fixed-rate, run-to-completion scheduler driven by hal::Clock.
//
// The board's main loop calls Poll() as often as it can; each task runs when
// its next release time has come, in the order the tasks were added (add
// the control loop first: it then runs first when several are due).
// Releases are on a fixed grid t0 + k * period, so a task's rate does not
// drift with the lateness of individual runs. A task found so late that
// whole periods went by without a run has missed releases: each one counts
// as an overrun, and the task then runs once and rejoins the grid (no burst
// of catch-up runs). On the sim the same code runs on the virtual clock.
#ifndef CDRA_APP_SCHEDULER_H_
#define CDRA_APP_SCHEDULER_H_

#include <cstdint>

#include "cdra/hal/hal.h"

namespace cdra::app {

// One periodic job. Defined inline (no key function), so test code built
// with RTTI can derive from it while the firmware is built without.
class Task {
 public:
  virtual ~Task() = default;
  // now_us: the clock when the run started; period_us: the nominal step.
  virtual void Run(uint64_t now_us, uint32_t period_us) = 0;
};

struct TaskStats {
  uint32_t runs = 0;
  uint32_t overruns = 0;     // releases missed (no run in that period)
  uint32_t max_late_us = 0;  // worst start delay after a release
  uint32_t max_exec_us = 0;  // worst run time
};

class Scheduler {
 public:
  static constexpr int kMaxTasks = 4;

  explicit Scheduler(const hal::Clock& clock) : clock_(clock) {}

  // Adds a task with its period (> 0); first release one period from now.
  // Returns its id, or -1 if the table is full or the period is 0.
  int Add(Task* task, uint32_t period_us);

  // Runs every task whose release has come. Returns how many ran.
  int Poll();

  const TaskStats& Stats(int id) const { return slots_[id].stats; }
  // Sum of overruns over all tasks.
  uint32_t TotalOverruns() const;
  int size() const { return count_; }

 private:
  struct Slot {
    Task* task = nullptr;
    uint32_t period_us = 0;
    uint64_t next_us = 0;
    TaskStats stats;
  };

  const hal::Clock& clock_;
  Slot slots_[kMaxTasks];
  int count_ = 0;
};

}  // namespace cdra::app

#endif  // CDRA_APP_SCHEDULER_H_
