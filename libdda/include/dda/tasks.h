// SPDX-License-Identifier: MIT
/// @file
/// The engine's one way to run work on other threads: a TaskSystem that enqueues a task and
/// finishes it, and ThreadPool, the default one, which every World owns (World::set_task_system
/// puts another in its place, e.g. an application's own scheduler or a pool shared by several
/// Worlds).
///
/// What the engine hands to it: the second half of the contact detection, the symbolic
/// analysis of a new matrix pattern made ahead of its factorisation, the simplicial copy of a
/// supernodal factor that low-rank updates need, and the workers of the supernodal
/// factorisation. None changes a result's bits: the same scene gives the same bits on any
/// number of threads, or when every task runs on the calling thread.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>

namespace dda {

/// Most threads a TaskSystem may offer, the calling one included (Settings::threads).
constexpr int kMaxThreads = 64;

/// Runs the engine's tasks. Box2D's enqueue / finish callbacks are the model: the engine calls
/// enqueue() with a task, goes on with its own work, and calls finish() exactly once with the
/// ticket enqueue() returned, before it reads what the task wrote.
class TaskSystem {
 public:
  virtual ~TaskSystem() = default;
  /// Threads the engine may keep busy at once, the calling one included (>= 1). The
  /// supernodal factorisation splits its tree over this many.
  virtual int threads() const = 0;
  /// Starts `task` on another thread, or queues it, or runs it at once on the calling thread.
  /// The engine's tasks do not throw (they carry their errors back themselves).
  virtual std::uint64_t enqueue(std::function<void()> task) = 0;
  /// Returns once the task of `ticket` has run (running it on the calling thread if no other
  /// thread has started it). Called once per ticket, by the thread that enqueued it.
  virtual void finish(std::uint64_t ticket) = 0;
};

/// The default TaskSystem: threads - 1 worker threads, started at the first task that needs one
/// (a scene that never hands work over starts none), and the calling thread, which takes back
/// a task no worker has started when it finishes it. threads = 1: every task runs at enqueue().
class ThreadPool final : public TaskSystem {
 public:
  /// threads: 1 to kMaxThreads (std::invalid_argument otherwise).
  explicit ThreadPool(int threads);
  ~ThreadPool() override;  ///< runs what is queued, then joins the workers
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const override;
  std::uint64_t enqueue(std::function<void()> task) override;
  void finish(std::uint64_t ticket) override;
  /// A new thread count (1 to kMaxThreads): the workers finish what they run and stop; tasks
  /// still queued wait for the new workers or for their finish().
  void set_threads(int threads);

 private:
  struct Shared;
  std::unique_ptr<Shared> shared_;
};

}  // namespace dda
