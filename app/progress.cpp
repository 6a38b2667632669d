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
  if (terminal_) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_draw_ < std::chrono::milliseconds(100) && done < total_) return;
    last_draw_ = now;
    draw(done, false);
    return;
  }
  const size_t decile = done * 10 / total_;
  if (decile > last_logged_decile_ && done < total_) {
    last_logged_decile_ = decile;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    spdlog::info("{}: {}/{} {} ({:.1f} {}/s){}{}", what_, done, total_, unit_, elapsed > 0 ? done / elapsed : 0.0, unit_,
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

void Progress::draw(size_t done, bool final) {
  constexpr int kWidth = 30;
  const double fraction = std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
  const int filled = static_cast<int>(fraction * kWidth);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 ? (total_ - std::min(done, total_)) / rate : 0.0;
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(kWidth, '.');
  // \033[K clears what a longer earlier line left on the right.
  std::fprintf(stderr, "\r%s [%s] %zu/%zu %s  %.1f %s/s  %s %.0fs  %s\033[K", what_.c_str(), bar.c_str(),
               std::min(done, total_), total_, unit_.c_str(), rate, unit_.c_str(), final ? "took" : "eta",
               final ? elapsed : eta, status_.c_str());
  std::fflush(stderr);
}

}  // namespace radar4d::app
