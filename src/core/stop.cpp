#include "core/stop.hpp"

#include <atomic>
#include <csignal>

namespace pebsim {

namespace {
// Lock-free, hence async-signal-safe (static_assert below).
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);
std::atomic<int> g_finishing{0};  // live FinishingScopes

extern "C" void on_stop_signal(int) {
  g_stop.store(true, std::memory_order_relaxed);
}
}  // namespace

bool stop_requested() noexcept {
  return g_stop.load(std::memory_order_relaxed);
}

void request_stop() noexcept {
  g_stop.store(true, std::memory_order_relaxed);
}

void clear_stop() noexcept {
  g_stop.store(false, std::memory_order_relaxed);
}

bool interrupt_pending() noexcept {
  return g_stop.load(std::memory_order_relaxed) && g_finishing.load(std::memory_order_relaxed) == 0;
}

FinishingScope::FinishingScope() noexcept {
  g_finishing.fetch_add(1);
}
FinishingScope::~FinishingScope() {
  g_finishing.fetch_sub(1);
}

void install_stop_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  // SA_RESETHAND: the second signal takes the default action (terminates at once).
  // SA_RESTART: system calls in flight (file writes, waitpid) resume instead of failing.
  sa.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace pebsim
