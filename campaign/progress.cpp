#include "campaign/progress.h"

#include <fmt/format.h>
#include <unistd.h>

namespace rockcut {

Progress::Progress(std::string what, double total, std::string unit, std::FILE* out)
    : what_(std::move(what)), total_(total), unit_(std::move(unit)), out_(out) {
  tty_ = isatty(fileno(out_)) != 0;
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::update(double done, const std::string& note) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.25 : 10.0)) return;
  last_ = now;
  print(done, note, false);
}

void Progress::finish(const std::string& note) {
  if (!enabled_) return;
  print(total_, note, true);
}

void Progress::stop(double done, const std::string& note) {
  if (!enabled_) return;
  print(done, note, true);
}

void Progress::print(double done, const std::string& note, bool final) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0.0 ? done / elapsed : 0.0;
  const double eta = rate > 0.0 ? (total_ - done) / rate : 0.0;
  const double pct = total_ > 0.0 ? 100.0 * done / total_ : 100.0;
  std::string line = fmt::format("{}: {:.4g}/{:.4g} {} ({:.0f}%), {:.3g} {}/s, elapsed {:.0f} s",
                                 what_, done, total_, unit_, pct, rate, unit_, elapsed);
  if (!final) line += fmt::format(", ETA {:.0f} s", eta);
  if (!note.empty()) line += ", " + note;
  if (tty_) {
    fmt::print(out_, "\r\033[K{}{}", line, final ? "\n" : "");
  } else {
    fmt::print(out_, "{}\n", line);
  }
  std::fflush(out_);
}

}  // namespace rockcut
