// Stopping `rockcut run` cleanly on SIGTERM (what Slurm sends at a time limit) and SIGINT.
// The handler only records the signal; the runner's jobs notice it at their next progress
// report and unwind (Interrupted), and the runner puts what was running back to pending.
#pragma once

#include <stdexcept>
#include <string>

namespace rockcut {

// Thrown by a job that stops because a stop signal arrived.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};

// Catches SIGTERM and SIGINT while it lives (the previous handlers come back after). Each
// handler fires once: a second Ctrl-C or SIGTERM kills the process at once, as usual.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};

// The stop signal caught since the last StopSignals was made, or 0.
int stop_signal();
void throw_if_stopped();
// Waits up to `timeout_s` for a stop signal (returns at once when one has come): stop_signal().
int wait_for_stop_signal(double timeout_s);

// "SIGTERM", "SIGINT", else "signal N".
std::string signal_name(int signal);

}  // namespace rockcut
