// SPDX-License-Identifier: MIT
// A task handed to the World's TaskSystem (dda/tasks.h) with its result: what std::future is
// to std::async. The task's value or error is carried back here, so no TaskSystem sees an
// exception; a Task still pending when it is destroyed is finished first (the task may write
// into what its owner is about to free).
#pragma once
#include <exception>
#include <memory>
#include <optional>
#include <type_traits>
#include <utility>

#include "dda/tasks.h"

namespace dda {

template <class T>
class Task {
 public:
  Task() = default;
  ~Task() { wait_quietly(); }
  Task(Task&& o) noexcept { *this = std::move(o); }
  Task& operator=(Task&& o) noexcept {
    if (this != &o) {
      wait_quietly();
      system_ = std::exchange(o.system_, nullptr);
      ticket_ = o.ticket_;
      result_ = std::move(o.result_);
    }
    return *this;
  }
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;

  // Hands `fn` (T fn()) to `system`.
  template <class Fn>
  static Task start(TaskSystem& system, Fn fn) {
    Task t;
    t.result_ = std::make_shared<Result>();
    t.ticket_ = system.enqueue([r = t.result_, fn = std::move(fn)]() mutable {
      try {
        if constexpr (std::is_void_v<T>)
          fn();
        else
          r->value.emplace(fn());
      } catch (...) {
        r->error = std::current_exception();
      }
    });
    t.system_ = &system;
    return t;
  }

  bool valid() const { return result_ != nullptr; }
  // Returns once the task has run.
  void wait() {
    if (system_) std::exchange(system_, nullptr)->finish(ticket_);
  }
  // The task's value (rethrowing its error); the Task is empty afterwards.
  T get() {
    wait();
    std::shared_ptr<Result> r = std::move(result_);
    if (r->error) std::rethrow_exception(r->error);
    if constexpr (!std::is_void_v<T>) return std::move(*r->value);
  }

 private:
  struct Empty {};
  struct Result {
    std::optional<std::conditional_t<std::is_void_v<T>, Empty, T>> value;
    std::exception_ptr error;
  };
  void wait_quietly() noexcept {
    try {
      wait();
    } catch (...) {  // (a TaskSystem's own failure; the task's error stays in result_)
    }
  }
  TaskSystem* system_ = nullptr;
  std::uint64_t ticket_ = 0;
  std::shared_ptr<Result> result_;
};

}  // namespace dda
