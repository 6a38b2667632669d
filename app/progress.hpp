// Progress of long runs: a redrawn bar when stderr is a terminal, plain log lines otherwise
// (so CI logs and pipes stay readable).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

namespace radar4d::app {

class Progress {
 public:
  Progress(std::string what, size_t total, std::string unit);
  ~Progress();
  // `done` items finished so far; `status` (e.g. "loss 0.43 · val dice 0.61") is shown after
  // the bar and in the log lines until the next one replaces it. The rate and the time left
  // count from the first call, so a resumed run (whose first report is, say, step 1501 of
  // 2000) shows its own pace, and its first log line comes at the next tenth, not at once.
  void advance(size_t done, std::string_view status = {});
  void finish();

 private:
  void draw(size_t done, bool final);
  // Items per second since the first advance(); 0 until one more item is done.
  double rate(size_t done, std::chrono::steady_clock::time_point now) const;

  std::string what_;
  size_t total_;
  std::string unit_;
  std::string status_;
  bool terminal_;
  bool finished_ = false;
  size_t last_logged_decile_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  bool reported_ = false;  // advance() was called: first_done_ and first_time_ hold its first call
  size_t first_done_ = 0;
  std::chrono::steady_clock::time_point first_time_;
};

}  // namespace radar4d::app
