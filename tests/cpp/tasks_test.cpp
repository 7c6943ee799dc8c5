// SPDX-License-Identifier: MIT
// The engine's one task mechanism (dda/tasks.h): ThreadPool runs each task once, takes a task
// back that no worker started, carries a task's error to finish(); a World gives the same bits
// on any thread count and on a TaskSystem of its user's that runs every task at once.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "dda/dda.h"
#include "dda/solver.h"
#include "dda/tasks.h"
#include "dda/verification_scenes.h"
#include "task.h"

using namespace dda;

TEST(ThreadPool, RunsEveryTaskOnceOnAnyThreadCount) {
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(threads);
    ThreadPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    std::vector<std::atomic<int>> runs(50);
    std::vector<std::uint64_t> tickets;
    for (auto& r : runs) tickets.push_back(pool.enqueue([&r] { ++r; }));
    for (std::uint64_t t : tickets) pool.finish(t);
    for (auto& r : runs) EXPECT_EQ(r.load(), 1);
  }
}

TEST(ThreadPool, OneThreadRunsTheTaskAtEnqueueOnTheCaller) {
  ThreadPool pool(1);
  std::thread::id ran_on;
  const std::uint64_t t = pool.enqueue([&] { ran_on = std::this_thread::get_id(); });
  EXPECT_EQ(ran_on, std::this_thread::get_id());  // (before finish)
  pool.finish(t);
}

// The one worker is held by a task that waits for the caller; a second task queued behind it
// is taken back by finish() and run on the caller instead of waiting (no deadlock).
TEST(ThreadPool, FinishRunsATaskNoWorkerStartedOnTheCaller) {
  ThreadPool pool(2);
  std::mutex m;
  std::condition_variable cv;
  bool started = false, release = false;
  const std::uint64_t busy = pool.enqueue([&] {
    std::unique_lock<std::mutex> lock(m);
    started = true;
    cv.notify_all();
    cv.wait(lock, [&] { return release; });
  });
  {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return started; });
  }
  std::thread::id ran_on;
  const std::uint64_t queued = pool.enqueue([&] { ran_on = std::this_thread::get_id(); });
  pool.finish(queued);
  EXPECT_EQ(ran_on, std::this_thread::get_id());
  {
    std::lock_guard<std::mutex> lock(m);
    release = true;
  }
  cv.notify_all();
  pool.finish(busy);
}

TEST(ThreadPool, CarriesATasksErrorToFinishAndRefusesBadCounts) {
  for (int threads : {1, 2}) {
    ThreadPool pool(threads);
    const std::uint64_t t = pool.enqueue([] { throw std::runtime_error("task failed"); });
    EXPECT_THROW(pool.finish(t), std::runtime_error);
    EXPECT_THROW(pool.finish(t), std::logic_error) << "a ticket is finished once";
  }
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
  EXPECT_THROW(ThreadPool(kMaxThreads + 1), std::invalid_argument);
  ThreadPool pool(2);
  EXPECT_THROW(pool.set_threads(0), std::invalid_argument);
  EXPECT_EQ(pool.threads(), 2);
}

// A task queued when the pool shrinks to one thread runs at its finish(); one queued before
// it grows runs on the new workers.
TEST(ThreadPool, TasksQueuedAcrossAThreadCountChangeStillRun) {
  ThreadPool pool(2);
  std::atomic<int> runs{0};
  std::vector<std::uint64_t> tickets;
  for (int k = 0; k < 20; ++k) tickets.push_back(pool.enqueue([&] { ++runs; }));
  pool.set_threads(1);
  pool.set_threads(3);
  for (std::uint64_t t : tickets) pool.finish(t);
  EXPECT_EQ(runs.load(), 20);
}

TEST(Task, CarriesTheValueAndTheErrorAndWaitsWhenDestroyed) {
  ThreadPool pool(2);
  Task<int> answer = Task<int>::start(pool, [] { return 42; });
  EXPECT_TRUE(answer.valid());
  EXPECT_EQ(answer.get(), 42);
  EXPECT_FALSE(answer.valid());
  Task<void> failing = Task<void>::start(pool, [] { throw InputError("in a task"); });
  EXPECT_THROW(failing.get(), InputError);
  std::atomic<bool> done{false};
  {
    Task<void> slow = Task<void>::start(pool, [&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      done = true;
    });
  }  // (destroyed pending: waits)
  EXPECT_TRUE(done.load());
}

namespace {
// A user's TaskSystem: claims three threads and runs every task at once, counting them.
class InlineTasks final : public TaskSystem {
 public:
  int threads() const override { return 3; }
  std::uint64_t enqueue(std::function<void()> task) override {
    task();
    return ++enqueued;
  }
  void finish(std::uint64_t) override { ++finished; }
  long enqueued = 0, finished = 0;
};
}  // namespace

// The 500-grain box of the pinned states (the CHOLMOD path: analyses ahead, factor copies
// ahead, the supernodal kernel where the factor is supernodal) gives its pinned bits on one
// thread, on three, and on a TaskSystem that runs every task at once, switched between steps.
TEST(Tasks, TheBitsDoNotDependOnTheThreadsOrOnTheTaskSystem) {
  Scene scene = scenes::granular_box(20, 25);
  scene.settings.threads = 1;
  World one(scene);
  one.run(300);
  scene.settings.threads = 3;
  World three(scene);
  InlineTasks inline_tasks;
  three.run(100);
  three.set_task_system(&inline_tasks);
  three.run(100);
  three.set_task_system(nullptr);
  three.set_threads(2);
  three.run(100);
  std::printf("[measured] 500-grain box: %ld tasks run at once in 100 steps (%ld analyses ahead)\n",
              inline_tasks.enqueued, three.solver_state().analyses_ahead);
  EXPECT_GT(inline_tasks.enqueued, 0) << "the steps handed no task to the user's TaskSystem";
  EXPECT_EQ(inline_tasks.finished, inline_tasks.enqueued);
  EXPECT_EQ(one.state_hash(), 0x97ed55dcbd7e29e0ULL);
  EXPECT_EQ(three.state_hash(), 0x97ed55dcbd7e29e0ULL);
}

// A World moved while the solver's tasks run keeps them: they hold the pool, not the World.
TEST(Tasks, AMovedWorldKeepsItsPoolAndItsBits) {
  World first(scenes::granular_box(20, 25));
  first.run(150);
  World moved(std::move(first));
  moved.run(150);
  EXPECT_EQ(moved.state_hash(), 0x97ed55dcbd7e29e0ULL);
  EXPECT_EQ(moved.tasks().threads(), moved.settings().threads);
}
