#pragma once

// "label: 340/1000 runs, 85.2 runs/s, ETA 8 s" on stderr: rewritten in place
// on a terminal, one line every 10 % otherwise; nothing when quiet. Before
// kMinSecondsForRate have passed a line has no rate and no ETA ("label:
// 1/100 runs"); the last line has the total time.

#include <chrono>
#include <string>

namespace avoidlab {

class ProgressLine {
 public:
  static constexpr double kMinSecondsForRate = 1.0;
  ProgressLine(std::string label, bool quiet);
  void Update(long long done, long long total);

 private:
  std::string label_;
  bool quiet_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_{};
  long long last_decile_ = -1;
};

}  // namespace avoidlab
