#pragma once
/// Cooperative stop on SIGINT/SIGTERM (docs/reliability.md, "Signals").
///
/// The signal handler only sets a flag. Long loops poll it: between DEM steps the drivers stop
/// and write their results; inside a phase that has no consistent state until it ends (a fill, a
/// neighbour-list build, a coolant solve, a coupling exchange) the loop throws
/// pebsim::Interrupted, which the drivers turn into a summary with status "interrupted" and exit
/// code 130. The first signal restores the default action, so a second Ctrl-C kills at once.
#include <cstdint>
#include <exception>

namespace pebsim {

/// Thrown out of a long loop when a stop was requested. Deliberately not a pebsim::Error: an
/// interruption is not a user error (exit code 130, status "interrupted", not 2 and "failed"),
/// and the `catch (const Error&)` blocks that record failures must not swallow it.
class Interrupted : public std::exception {
 public:
  const char* what() const noexcept override { return "interrupted by a stop request"; }
};

/// True once SIGINT or SIGTERM arrived (after install_stop_handler) or request_stop() was called.
/// Async-signal-safe and cheap (one relaxed atomic load).
bool stop_requested() noexcept;

/// Requests a stop as a signal would (tests; also safe from another thread).
void request_stop() noexcept;

/// Clears a request (tests; a driver never clears it).
void clear_stop() noexcept;

/// Installs the handler for SIGINT and SIGTERM: the first signal sets the flag and restores the
/// default action (SA_RESETHAND), so a second signal terminates the process at once.
void install_stop_handler();

/// True when a stop was requested and no FinishingScope is alive: what the polls test.
bool interrupt_pending() noexcept;

/// Throws Interrupted when interrupt_pending().
inline void throw_if_stopped() {
  if (interrupt_pending()) throw Interrupted();
}

/// While one is alive (any thread), the polls do not throw: a driver writes its results after a
/// stop under one, since those results are what the stop asks for (e.g. the coupled run maps the
/// pebbles to the grid once more for their temperatures). stop_requested() is unaffected.
class FinishingScope {
 public:
  FinishingScope() noexcept;
  ~FinishingScope();
  FinishingScope(const FinishingScope&) = delete;
  FinishingScope& operator=(const FinishingScope&) = delete;
};

/// Polls the flag every `interval` calls: cheap enough for loops with tiny bodies.
class StopPoll {
 public:
  explicit StopPoll(std::uint32_t interval = 1024) : interval_(interval) {}
  /// Throws Interrupted when a stop was requested (checked every interval-th call).
  void operator()() {
    if (++count_ >= interval_) {
      count_ = 0;
      throw_if_stopped();
    }
  }

 private:
  std::uint32_t interval_;
  std::uint32_t count_ = 0;
};

}  // namespace pebsim
