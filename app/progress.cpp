#include "app/progress.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>

namespace radar4d::app {

Progress::Progress(std::string what, size_t total, std::string unit)
    : what_(std::move(what)),
      total_(std::max<size_t>(total, 1)),
      unit_(std::move(unit)),
      terminal_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_ - std::chrono::seconds(1)) {}

Progress::~Progress() {
  if (terminal_ && !finished_) std::fputc('\n', stderr);
}

void Progress::advance(size_t done, std::string_view status) {
  if (!status.empty()) status_ = status;
  const auto now = std::chrono::steady_clock::now();
  if (!reported_) {
    reported_ = true;
    first_done_ = done;
    first_time_ = now;
    last_logged_decile_ = std::min(done, total_) * 10 / total_;
  }
  if (terminal_) {
    if (now - last_draw_ < std::chrono::milliseconds(100) && done < total_) return;
    last_draw_ = now;
    draw(done, false);
    return;
  }
  const size_t decile = done * 10 / total_;
  if (decile > last_logged_decile_ && done < total_) {
    last_logged_decile_ = decile;
    spdlog::info("{}: {}/{} {} ({:.1f} {}/s){}{}", what_, done, total_, unit_, rate(done, now), unit_,
                 status_.empty() ? "" : "  ", status_);
  }
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (terminal_) {
    draw(total_, true);
    std::fputc('\n', stderr);
  }
}

double Progress::rate(size_t done, std::chrono::steady_clock::time_point now) const {
  const double seconds = std::chrono::duration<double>(now - first_time_).count();
  return reported_ && done > first_done_ && seconds > 0 ? static_cast<double>(done - first_done_) / seconds : 0.0;
}

void Progress::draw(size_t done, bool final) {
  constexpr int kWidth = 30;
  const double fraction = std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
  const int filled = static_cast<int>(fraction * kWidth);
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double per_second = rate(done, now);
  const double eta = per_second > 0 ? (total_ - std::min(done, total_)) / per_second : 0.0;
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(kWidth, '.');
  // \033[K clears what a longer earlier line left on the right.
  std::fprintf(stderr, "\r%s [%s] %zu/%zu %s  %.1f %s/s  %s %.0fs  %s\033[K", what_.c_str(), bar.c_str(),
               std::min(done, total_), total_, unit_.c_str(), per_second, unit_.c_str(), final ? "took" : "eta",
               final ? elapsed : eta, status_.c_str());
  std::fflush(stderr);
}

}  // namespace radar4d::app
