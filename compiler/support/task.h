#pragma once
// Recursion without the call stack: walks over the graph (lowering, the GLSL emitter, the evaluator)
// are written as if they recursed once per graph level, but each level is a C++20 coroutine whose
// frame lives on the heap, and `run_task` drives them from one loop. A scene may be as deep as the
// format allows (1,000 levels, spec/diagnostics.md) on any thread's stack, whatever the compiler
// inlines: the native stack never holds more than the driver and one coroutine's resumption.
//
//   Task<int> depth(const Tree& t) {              // a coroutine: it co_awaits and co_returns
//     int d = 0;
//     for (const Tree& kid : t.kids) d = std::max(d, co_await depth(kid));
//     co_return d + 1;
//   }
//   int d = run_task(depth(tree));                // from ordinary code
//
// How: a Task starts suspended. Awaiting it pushes its coroutine on the driver's stack and suspends
// the awaiting one; the driver resumes whatever is on top, and pops a coroutine once it has finished,
// so that its awaiter, next on the stack, resumes with the result (or the exception it threw).
// Symmetric transfer would need no driver, but only optimizing builds turn it into a tail call.
#include <coroutine>
#include <cstddef>
#include <new>
#include <exception>
#include <optional>
#include <utility>
#include <vector>

namespace sdfc {

namespace task_detail {

struct Driver {
  std::vector<std::coroutine_handle<>> stack;  // the innermost running coroutine last
};
// The driver of the run_task call on this thread (run_task calls nest: each has its own).
inline thread_local Driver* current_driver = nullptr;

// Coroutine frames are allocated and freed once per node and batch (the evaluator's inner loop):
// freed frames are kept per thread, by size in steps of 64 bytes, for the next of their size.
class FramePool {
 public:
  static constexpr std::size_t kStep = 64, kClasses = 64, kKeep = 1024;  // frames up to 4 KiB, 1024 each
  ~FramePool() {
    for (auto& list : free_)
      for (void* p : list) ::operator delete(p);
  }
  void* allocate(std::size_t n) {
    const std::size_t c = (n + kStep - 1) / kStep;
    if (c < kClasses && !free_[c].empty()) {
      void* p = free_[c].back();
      free_[c].pop_back();
      return p;
    }
    return ::operator new(c < kClasses ? c * kStep : n);
  }
  void release(void* p, std::size_t n) noexcept {
    const std::size_t c = (n + kStep - 1) / kStep;
    if (c < kClasses && free_[c].size() < kKeep) {
      try {
        free_[c].push_back(p);
        return;
      } catch (...) {
      }
    }
    ::operator delete(p);
  }

 private:
  std::vector<void*> free_[kClasses];
};
inline thread_local FramePool frame_pool;

struct PromiseBase {
  static void* operator new(std::size_t n) { return frame_pool.allocate(n); }
  static void operator delete(void* p, std::size_t n) noexcept { frame_pool.release(p, n); }
  std::exception_ptr error;
  std::suspend_always initial_suspend() noexcept { return {}; }
  std::suspend_always final_suspend() noexcept { return {}; }
  void unhandled_exception() noexcept { error = std::current_exception(); }
};

}  // namespace task_detail

template <typename T = void>
class [[nodiscard]] Task {
 public:
  struct promise_type : task_detail::PromiseBase {
    std::optional<T> value;
    Task get_return_object() { return Task(std::coroutine_handle<promise_type>::from_promise(*this)); }
    template <typename U>
    void return_value(U&& v) {
      value.emplace(std::forward<U>(v));
    }
  };

  Task(Task&& o) noexcept : h_(std::exchange(o.h_, {})) {}
  Task& operator=(Task&&) = delete;
  ~Task() {
    if (h_) h_.destroy();
  }

  // co_await task: runs it (through the driver) and gives its result.
  bool await_ready() const noexcept { return false; }
  void await_suspend(std::coroutine_handle<>) const { task_detail::current_driver->stack.push_back(h_); }
  T await_resume() {
    if (h_.promise().error) std::rethrow_exception(h_.promise().error);
    return std::move(*h_.promise().value);
  }

 private:
  template <typename U>
  friend U run_task(Task<U> t);
  explicit Task(std::coroutine_handle<promise_type> h) : h_(h) {}
  std::coroutine_handle<promise_type> h_;
};

template <>
class [[nodiscard]] Task<void> {
 public:
  struct promise_type : task_detail::PromiseBase {
    Task get_return_object() { return Task(std::coroutine_handle<promise_type>::from_promise(*this)); }
    void return_void() noexcept {}
  };

  Task(Task&& o) noexcept : h_(std::exchange(o.h_, {})) {}
  Task& operator=(Task&&) = delete;
  ~Task() {
    if (h_) h_.destroy();
  }

  bool await_ready() const noexcept { return false; }
  void await_suspend(std::coroutine_handle<>) const { task_detail::current_driver->stack.push_back(h_); }
  void await_resume() const {
    if (h_.promise().error) std::rethrow_exception(h_.promise().error);
  }

 private:
  template <typename U>
  friend U run_task(Task<U> t);
  explicit Task(std::coroutine_handle<promise_type> h) : h_(h) {}
  std::coroutine_handle<promise_type> h_;
};

// Runs a task and everything it awaits to completion on this thread; returns its result or rethrows
// what it threw.
template <typename T>
T run_task(Task<T> t) {
  task_detail::Driver driver;
  task_detail::Driver* outer = std::exchange(task_detail::current_driver, &driver);
  struct Restore {
    task_detail::Driver* outer;
    ~Restore() { task_detail::current_driver = outer; }
  } restore{outer};
  driver.stack.push_back(t.h_);
  while (!driver.stack.empty()) {
    std::coroutine_handle<> top = driver.stack.back();
    if (top.done()) {
      driver.stack.pop_back();  // its awaiter, now on top, takes the result when it resumes
      continue;
    }
    top.resume();  // runs until it finishes or awaits a task (which it pushes)
  }
  return t.await_resume();
}

}  // namespace sdfc
