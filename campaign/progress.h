// Progress of a long run: a live line (done/total, rate, ETA) on a terminal, plain
// log lines at a modest cadence otherwise (CI logs, batch systems).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace rockcut {

class Progress {
 public:
  Progress(std::string what, double total, std::string unit, std::FILE* out = stderr);
  // Reports `done` units; cheap to call often (prints at most every few seconds
  // to a log, a few times a second to a terminal).
  void update(double done, const std::string& note = "");
  void finish(const std::string& note = "");
  // Ends the line at `done` units: a run stopped before the end.
  void stop(double done, const std::string& note = "");
  void set_enabled(bool on) { enabled_ = on; }

 private:
  void print(double done, const std::string& note, bool final);
  std::string what_;
  double total_;
  std::string unit_;
  std::FILE* out_;
  bool tty_;
  bool enabled_ = true;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace rockcut
