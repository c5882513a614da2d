#include "avoidlab/study/progress_line.h"

#include <unistd.h>

#include <cstdio>

namespace avoidlab {

ProgressLine::ProgressLine(std::string label, bool quiet)
    : label_(std::move(label)),
      quiet_(quiet),
      tty_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()) {}

void ProgressLine::Update(long long done, long long total) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const bool last = done == total;
  if (tty_) {
    if (!last && now - last_print_ < std::chrono::milliseconds(250)) return;
  } else {
    const long long decile = done * 10 / total;
    if (!last && decile == last_decile_) return;
    last_decile_ = decile;
  }
  last_print_ = now;
  const char* end = tty_ && !last ? "   " : "\n";
  // A rate needs time to mean something: over the first runs of a fast
  // study it would be a million runs/s.
  if (!last && elapsed < kMinSecondsForRate) {
    std::fprintf(stderr, "%s%s: %lld/%lld runs%s", tty_ ? "\r" : "",
                 label_.c_str(), done, total, end);
    std::fflush(stderr);
    return;
  }
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 ? (total - done) / rate : 0.0;
  std::fprintf(stderr, "%s%s: %lld/%lld runs, %.1f runs/s, %s %.0f s%s",
               tty_ ? "\r" : "", label_.c_str(), done, total, rate,
               last ? "done in" : "ETA", last ? elapsed : eta, end);
  std::fflush(stderr);
}

}  // namespace avoidlab
