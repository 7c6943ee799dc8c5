// SPDX-License-Identifier: MIT
// ThreadPool (dda/tasks.h): one queue under one mutex. The engine hands over a few tasks a
// step (two or three, plus a worker per thread for a supernodal factorisation), so a lock per
// task costs nothing measurable beside the tasks themselves.
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include "dda/tasks.h"

namespace dda {

namespace {
void check_threads(int threads) {
  if (threads < 1 || threads > kMaxThreads)
    throw std::invalid_argument("ThreadPool: threads = " + std::to_string(threads) + ": must be 1 to " +
                                std::to_string(kMaxThreads));
}
}  // namespace

struct ThreadPool::Shared {
  struct Job {
    std::uint64_t ticket;
    std::function<void()> task;
  };
  std::mutex m;
  std::condition_variable work, done;
  std::deque<Job> queue;
  // Tickets enqueued and not yet finished: whether the task has run, and what it threw.
  struct Status {
    bool ran = false;
    std::exception_ptr error;
  };
  std::unordered_map<std::uint64_t, Status> open;
  std::vector<std::thread> workers;
  std::uint64_t next_ticket = 1;
  int threads = 1;
  bool stopping = false;

  static void run(Job& job, Status& status) {
    try {
      job.task();
    } catch (...) {
      status.error = std::current_exception();
    }
  }

  void worker_loop() {
    std::unique_lock<std::mutex> lock(m);
    for (;;) {
      work.wait(lock, [&] { return stopping || !queue.empty(); });
      if (stopping) return;
      Job job = std::move(queue.front());
      queue.pop_front();
      lock.unlock();
      Status status;
      run(job, status);
      lock.lock();
      Status& s = open[job.ticket];
      s.ran = true;
      s.error = status.error;
      done.notify_all();
    }
  }

  // Stops and joins the workers; the queue stays for the next ones or for finish().
  void stop_workers() {
    {
      std::lock_guard<std::mutex> lock(m);
      stopping = true;
    }
    work.notify_all();
    for (std::thread& t : workers) t.join();
    workers.clear();
    std::lock_guard<std::mutex> lock(m);
    stopping = false;
  }
};

ThreadPool::ThreadPool(int threads) : shared_(std::make_unique<Shared>()) {
  check_threads(threads);
  shared_->threads = threads;
}

ThreadPool::~ThreadPool() {
  shared_->stop_workers();
  // A task enqueued and never finished still runs: its owner may wait on what it writes.
  for (Shared::Job& job : shared_->queue) {
    Shared::Status ignored;
    Shared::run(job, ignored);
  }
}

int ThreadPool::threads() const { return shared_->threads; }

std::uint64_t ThreadPool::enqueue(std::function<void()> task) {
  Shared& s = *shared_;
  std::unique_lock<std::mutex> lock(s.m);
  const std::uint64_t ticket = s.next_ticket++;
  if (s.threads == 1) {
    lock.unlock();
    Shared::Job job{ticket, std::move(task)};
    Shared::Status status;
    Shared::run(job, status);
    lock.lock();
    status.ran = true;
    s.open.emplace(ticket, std::move(status));
    return ticket;
  }
  s.open.emplace(ticket, Shared::Status{});
  s.queue.push_back({ticket, std::move(task)});
  while (static_cast<int>(s.workers.size()) < s.threads - 1) s.workers.emplace_back([&s] { s.worker_loop(); });
  lock.unlock();
  s.work.notify_one();
  return ticket;
}

void ThreadPool::finish(std::uint64_t ticket) {
  Shared& s = *shared_;
  std::unique_lock<std::mutex> lock(s.m);
  auto it = s.open.find(ticket);
  if (it == s.open.end()) throw std::logic_error("ThreadPool::finish: ticket " + std::to_string(ticket) + " is not open");
  if (!it->second.ran) {
    // Not started by a worker: the caller runs it rather than wait for one to be free.
    for (auto q = s.queue.begin(); q != s.queue.end(); ++q) {
      if (q->ticket != ticket) continue;
      Shared::Job job = std::move(*q);
      s.queue.erase(q);
      lock.unlock();
      Shared::Status status;
      Shared::run(job, status);
      lock.lock();
      it = s.open.find(ticket);
      it->second.ran = true;
      it->second.error = status.error;
      break;
    }
    s.done.wait(lock, [&] { return s.open.at(ticket).ran; });
    it = s.open.find(ticket);
  }
  const std::exception_ptr error = it->second.error;
  s.open.erase(it);
  lock.unlock();
  if (error) std::rethrow_exception(error);
}

void ThreadPool::set_threads(int threads) {
  check_threads(threads);
  shared_->stop_workers();
  std::unique_lock<std::mutex> lock(shared_->m);
  shared_->threads = threads;
  const bool queued = !shared_->queue.empty();
  while (queued && static_cast<int>(shared_->workers.size()) < threads - 1)
    shared_->workers.emplace_back([s = shared_.get()] { s->worker_loop(); });
  lock.unlock();
  shared_->work.notify_all();
}

}  // namespace dda
