// SPDX-License-Identifier: MIT
// The BLAS's thread count (linear_solve.h): found by name at run time, so that the factor's
// bits do not depend on a threaded BLAS's defaults.
#include <dlfcn.h>

#include <string>

#include "dda/errors.h"
#include "linear_solve.h"

namespace dda {

namespace {
// OpenBLAS's thread calls, looked up in the process (RTLD_DEFAULT) so that libdda links only
// libblas.so.3, whichever BLAS it is. All null for a BLAS without them.
struct BlasThreadCalls {
  void (*set)(int) = nullptr;
  int (*get)() = nullptr;
  char* (*config)() = nullptr;
  int (*shutdown)() = nullptr;  // OpenBLAS's blas_thread_shutdown_ (its pthread build only)
};
const BlasThreadCalls& blas_thread_calls() {
  static const BlasThreadCalls calls = [] {
    BlasThreadCalls c;
    c.set = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    c.get = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    c.config = reinterpret_cast<char* (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_config"));
    c.shutdown = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "blas_thread_shutdown_"));
    if (!c.set || !c.get) c = BlasThreadCalls{};
    return c;
  }();
  return calls;
}
}  // namespace

// OpenBLAS's pthread build starts its worker threads when it loads, and they spin before they
// sleep: 0.04-0.09 s of CPU in a process that loads it and sleeps 0.3 s, against 0.004 s after
// blas_thread_shutdown_ (measured on 2 cores), whatever openblas_set_num_threads says. The
// engine's own BLAS calls run on one thread, so a new solver state stops the idle workers;
// OpenBLAS starts them again by itself when a later call runs on more threads (a user's, or
// SolverDiagnostics::factor_blas_threads), and the thread count is left as it is.
void release_idle_blas_threads() {
  const BlasThreadCalls& c = blas_thread_calls();
  if (c.shutdown) c.shutdown();
}

std::string blas_description() {
  const BlasThreadCalls& c = blas_thread_calls();
  if (!c.set) return "a BLAS without thread control (taken as single-threaded)";
  return c.config ? c.config() : "OpenBLAS";
}

bool blas_thread_control() { return blas_thread_calls().set != nullptr; }

int blas_threads() {
  const BlasThreadCalls& c = blas_thread_calls();
  return c.get ? c.get() : 1;
}

void use_blas_threads(int threads) {
  const std::string head = "BLAS threads " + std::to_string(threads) + ": ";
  if (threads < 1) throw InputError(head + "must be at least 1");
  const BlasThreadCalls& c = blas_thread_calls();
  if (!c.set) {
    if (threads > 1) throw InputError(head + "the BLAS (" + blas_description() + ") offers no thread control");
    return;
  }
  if (c.get() == threads) return;
  c.set(threads);
  if (c.get() != threads)
    throw InputError(head + "the BLAS (" + blas_description() + ") runs at most " + std::to_string(c.get()) + " threads");
}

}  // namespace dda
