// The progress reports' log lines (app/progress.hpp): the rate a resumed run shows is its own.
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "app/progress.hpp"

namespace radar4d::app {
namespace {

// The log lines written while `body` runs (spdlog's default logger, pattern "%v").
template <class Body>
std::string logged(const Body& body) {
  std::ostringstream text;
  auto previous = spdlog::default_logger();
  auto capture = std::make_shared<spdlog::logger>("capture", std::make_shared<spdlog::sinks::ostream_sink_mt>(text));
  capture->set_pattern("%v");
  spdlog::set_default_logger(capture);
  body();
  spdlog::set_default_logger(previous);
  return text.str();
}

// The number before " steps/s" in a log line.
double logged_rate(const std::string& line) {
  const std::size_t at = line.find(" steps/s");
  const std::size_t open = line.rfind('(', at);
  return std::strtod(line.c_str() + open + 1, nullptr);
}

TEST(Progress, AResumedRunLogsItsOwnRateFromTheNextTenth) {
  // A terminal gets the redrawn bar instead of log lines.
  if (isatty(fileno(stderr)) != 0) GTEST_SKIP() << "stderr is a terminal";
  constexpr auto kPause = std::chrono::milliseconds(200);
  Progress progress("train", 2000, "steps");
  const std::string first = logged([&] { progress.advance(1501); });  // resumed at 1500 (decile 7)
  std::this_thread::sleep_for(kPause);
  progress.advance(1599);  // still decile 7
  const std::string later = logged([&] { progress.advance(1600); });
  EXPECT_EQ(first, "") << "the first report's tenth was passed before this process began";
  ASSERT_NE(later.find("train: 1600/2000 steps"), std::string::npos) << later;
  // 99 steps in at least 0.2 s: at most 495 steps/s (counting from step 0, 1600 steps over the
  // same time would show 8000).
  const double rate = logged_rate(later);
  EXPECT_GT(rate, 0) << later;
  EXPECT_LE(rate, 99 / (kPause.count() / 1000.0)) << later;
}

TEST(Progress, ARunFromTheStartLogsEachTenthOnce) {
  if (isatty(fileno(stderr)) != 0) GTEST_SKIP() << "stderr is a terminal";
  const std::string text = logged([] {
    Progress progress("train", 20, "steps");
    for (std::size_t done = 1; done <= 20; ++done) progress.advance(done);
  });
  // Tenths 1 … 9 (steps 2, 4, …, 18); the first report (step 1) and the last (20) log none.
  for (int step = 2; step <= 18; step += 2)
    EXPECT_NE(text.find("train: " + std::to_string(step) + "/20 steps"), std::string::npos) << text;
  EXPECT_EQ(text.find("train: 1/20"), std::string::npos) << text;
  EXPECT_EQ(text.find("train: 20/20"), std::string::npos) << text;
}

}  // namespace
}  // namespace radar4d::app
