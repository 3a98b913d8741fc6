#include "cdra/app/scheduler.h"

#include <gtest/gtest.h>

#include <vector>

#include "fake_hal.h"

namespace cdra::app {
namespace {

using testing::FakeClock;

class Recorder : public Task {
 public:
  Recorder(std::vector<int>* order, int id, FakeClock* clock = nullptr,
           uint64_t busy_us = 0)
      : order_(order), id_(id), clock_(clock), busy_us_(busy_us) {}
  void Run(uint64_t now_us, uint32_t period_us) override {
    times.push_back(now_us);
    period = period_us;
    if (order_ != nullptr) order_->push_back(id_);
    if (clock_ != nullptr) clock_->Advance(busy_us_);
  }
  std::vector<uint64_t> times;
  uint32_t period = 0;

 private:
  std::vector<int>* order_;
  int id_;
  FakeClock* clock_;
  uint64_t busy_us_;
};

// The control task at 1 kHz and housekeeping at 100 Hz, polled every 10 us
// of (virtual) time for one second: exactly 1000 and 100 runs, on the grid.
TEST(Scheduler, RunsEachTaskAtItsRate) {
  FakeClock clock;
  Scheduler s(clock);
  Recorder control(nullptr, 0), housekeeping(nullptr, 1);
  EXPECT_EQ(s.Add(&control, 1000), 0);
  EXPECT_EQ(s.Add(&housekeeping, 10000), 1);
  while (clock.now_us < 1000000) {
    clock.Advance(10);
    s.Poll();
  }
  EXPECT_EQ(s.Stats(0).runs, 1000u);
  EXPECT_EQ(s.Stats(1).runs, 100u);
  EXPECT_EQ(s.TotalOverruns(), 0u);
  EXPECT_EQ(control.period, 1000u);
  for (size_t k = 0; k < control.times.size(); ++k) {
    EXPECT_EQ(control.times[k], 1000 * (k + 1)) << k;
  }
  EXPECT_EQ(s.Stats(0).max_late_us, 0u);
}

// Polled irregularly (every 7 us or 300 us), the rate holds: releases are on
// a fixed grid, so lateness does not accumulate.
TEST(Scheduler, ARaggedMainLoopKeepsTheRate) {
  FakeClock clock;
  Scheduler s(clock);
  Recorder control(nullptr, 0);
  s.Add(&control, 1000);
  int k = 0;
  while (clock.now_us < 2000000) {
    clock.Advance(k++ % 2 ? 7 : 300);
    s.Poll();
  }
  EXPECT_NEAR(s.Stats(0).runs, 2000u, 1u);
  EXPECT_EQ(s.Stats(0).overruns, 0u);
  EXPECT_LE(s.Stats(0).max_late_us, 300u);
}

TEST(Scheduler, DueTasksRunInTheOrderAdded) {
  FakeClock clock;
  Scheduler s(clock);
  std::vector<int> order;
  Recorder a(&order, 0), b(&order, 1);
  s.Add(&a, 1000);
  s.Add(&b, 1000);
  clock.Advance(1000);
  EXPECT_EQ(s.Poll(), 2);
  EXPECT_EQ(order, (std::vector<int>{0, 1}));
  EXPECT_EQ(s.Poll(), 0);  // nothing due until the next release
}

// A main loop that stalls for 5.5 periods: the releases it slept through
// count as overruns, the task runs once (no burst of catch-up runs), and
// rejoins the grid.
TEST(Scheduler, MissedReleasesAreOverruns) {
  FakeClock clock;
  Scheduler s(clock);
  Recorder control(nullptr, 0);
  s.Add(&control, 1000);
  clock.Advance(1000);
  s.Poll();
  clock.Advance(5500);  // now 6500: releases at 2000..6000 were due
  EXPECT_EQ(s.Poll(), 1);
  EXPECT_EQ(s.Stats(0).overruns, 4u);  // 2000, 3000, 4000, 5000 missed
  EXPECT_EQ(s.Stats(0).max_late_us, 4500u);
  EXPECT_EQ(s.Poll(), 0);
  clock.Advance(400);  // 6900: next release is 7000
  EXPECT_EQ(s.Poll(), 0);
  clock.Advance(100);
  EXPECT_EQ(s.Poll(), 1);
  EXPECT_EQ(s.Stats(0).runs, 3u);
  EXPECT_EQ(s.TotalOverruns(), 4u);
}

// A task that takes longer than its period overruns itself.
TEST(Scheduler, ATaskSlowerThanItsPeriodOverruns) {
  FakeClock clock;
  Scheduler s(clock);
  Recorder slow(nullptr, 0, &clock, 2500);
  s.Add(&slow, 1000);
  for (int k = 0; k < 10; ++k) {
    clock.Advance(1);
    s.Poll();
    clock.Advance(999);
    s.Poll();
  }
  EXPECT_EQ(s.Stats(0).max_exec_us, 2500u);
  EXPECT_GT(s.Stats(0).overruns, 0u);
  // Every run eats 2.5 periods: runs + overruns cover the elapsed periods.
  const uint64_t elapsed_periods = clock.now_us / 1000;
  EXPECT_NEAR(s.Stats(0).runs + s.Stats(0).overruns, elapsed_periods, 3u);
}

TEST(Scheduler, RefusesWhatItCannotRun) {
  FakeClock clock;
  Scheduler s(clock);
  Recorder t(nullptr, 0);
  EXPECT_EQ(s.Add(&t, 0), -1);
  EXPECT_EQ(s.Add(nullptr, 1000), -1);
  for (int k = 0; k < Scheduler::kMaxTasks; ++k) EXPECT_EQ(s.Add(&t, 1000), k);
  EXPECT_EQ(s.Add(&t, 1000), -1);
  EXPECT_EQ(s.size(), Scheduler::kMaxTasks);
}

}  // namespace
}  // namespace cdra::app
