#pragma once

// Helpers shared by the tuning tests: a fresh temporary directory, a file's
// bytes (a journal's without its timings), a fake clock, a parameter declared
// by hand.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "avoidlab/tuning/parameter_space.h"
#include "avoidlab/tuning/search.h"

namespace avoidlab::testing {

// A new empty directory named after the running test and `name`.
inline std::filesystem::path FreshDirectory(const std::string& name) {
  const ::testing::TestInfo* test =
      ::testing::UnitTest::GetInstance()->current_test_info();
  std::string id =
      std::string(test->test_suite_name()) + "_" + test->name() + "_" + name;
  for (char& c : id) {
    if (c == '/') c = '_';
  }
  const auto dir = std::filesystem::temp_directory_path() / ("avoidlab_" + id);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A journal's bytes without each line's measured "timing" object (the
// estimators' time per track-step is real even with a fake clock).
inline std::string JournalWithoutTiming(const std::filesystem::path& path) {
  std::string text = ReadFile(path);
  const std::string key = "\"timing\":{";
  for (std::size_t at = text.find(key); at != std::string::npos;
       at = text.find(key, at)) {
    text.erase(at, text.find('}', at) + 1 - at);  // a flat object
  }
  return text;
}

// Advances by `step` seconds at every call: an evaluation (read before and
// after) takes `step` on this clock.
inline Clock FakeClock(double step) {
  auto now = std::make_shared<double>(0.0);
  return [now, step] { return *now += step; };
}

inline Parameter MakeParameter(std::string key, double lo, double hi,
                               SearchScale scale, double start,
                               bool integer = false) {
  Parameter p;
  p.key = std::move(key);
  p.lo = lo;
  p.hi = hi;
  p.scale = scale;
  p.start = start;
  p.integer = integer;
  return p;
}

}  // namespace avoidlab::testing
