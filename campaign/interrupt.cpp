#include "campaign/interrupt.h"

#include <fmt/format.h>
#include <semaphore.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <ctime>

namespace rockcut {

namespace {

std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

sem_t g_stop_posted;  // posted by the handler (sem_post is async-signal-safe) to wake waiters
struct sigaction g_previous_term, g_previous_int;

extern "C" void on_stop_signal(int signal) {
  g_stop_signal.store(signal);
  sem_post(&g_stop_posted);
}

}  // namespace

Interrupted::Interrupted(int signal)
    : std::runtime_error("interrupted by " + signal_name(signal)), signal_(signal) {}

StopSignals::StopSignals() {
  g_stop_signal.store(0);
  sem_init(&g_stop_posted, 0, 0);
  struct sigaction sa = {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGTERM, &sa, &g_previous_term);
  sigaction(SIGINT, &sa, &g_previous_int);
}

StopSignals::~StopSignals() {
  sigaction(SIGTERM, &g_previous_term, nullptr);
  sigaction(SIGINT, &g_previous_int, nullptr);
  sem_destroy(&g_stop_posted);
}

int stop_signal() { return g_stop_signal.load(); }

int wait_for_stop_signal(double timeout_s) {
  if (stop_signal() != 0) return stop_signal();
  timespec until{};
  clock_gettime(CLOCK_REALTIME, &until);
  const double whole = std::floor(timeout_s);
  until.tv_sec += static_cast<std::time_t>(whole);
  until.tv_nsec += static_cast<long>((timeout_s - whole) * 1e9);
  if (until.tv_nsec >= 1000000000L) ++until.tv_sec, until.tv_nsec -= 1000000000L;
  while (sem_timedwait(&g_stop_posted, &until) != 0 && errno == EINTR) {
  }
  return stop_signal();
}

void throw_if_stopped() {
  if (const int s = stop_signal()) throw Interrupted(s);
}

std::string signal_name(int signal) {
  if (signal == SIGTERM) return "SIGTERM";
  if (signal == SIGINT) return "SIGINT";
  return fmt::format("signal {}", signal);
}

}  // namespace rockcut
