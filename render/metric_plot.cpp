#include "render/metric_plot.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace radar4d::render {

cv::Mat3b metric_plot(const std::string& title, const std::string& x_label, const std::vector<double>& xs,
                      const std::vector<std::string>& x_ticks, const std::vector<PlotSeries>& series) {
  if (xs.empty() || x_ticks.size() != xs.size()) throw std::invalid_argument("metric_plot: needs one tick text per x");
  for (const PlotSeries& s : series) {
    if (s.values.size() != xs.size()) throw std::invalid_argument("metric_plot: series " + s.name + " has the wrong length");
  }
  constexpr int kWidth = 720, kHeight = 420, kLeft = 60, kRight = 30, kTop = 60, kBottom = 60;
  const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  cv::Mat3b image(kHeight, kWidth, cv::Vec3b(255, 255, 255));
  const int plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  const auto [lo_it, hi_it] = std::minmax_element(xs.begin(), xs.end());
  const double lo = *lo_it, span = *hi_it > *lo_it ? *hi_it - *lo_it : 1.0;
  auto x_of = [&](double x) {
    return xs.size() == 1 ? kLeft + plot_w / 2 : kLeft + static_cast<int>(std::lround((x - lo) / span * plot_w));
  };
  auto y_of = [&](double f) { return kTop + plot_h - static_cast<int>(std::lround(std::clamp(f, 0.0, 1.0) * plot_h)); };

  for (int i = 0; i <= 5; ++i) {
    const double f = i / 5.0;
    cv::line(image, {kLeft, y_of(f)}, {kLeft + plot_w, y_of(f)}, kGrid, 1);
    char text[16];
    std::snprintf(text, sizeof text, "%.1f", f);
    cv::putText(image, text, {kLeft - 36, y_of(f) + 5}, font, 0.45, kBlack, 1, cv::LINE_AA);
  }
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const int x = x_of(xs[i]);
    cv::line(image, {x, kTop + plot_h}, {x, kTop + plot_h + 5}, kBlack, 1);
    const int w = cv::getTextSize(x_ticks[i], font, 0.45, 1, nullptr).width;
    cv::putText(image, x_ticks[i], {x - w / 2, kTop + plot_h + 22}, font, 0.45, kBlack, 1, cv::LINE_AA);
  }
  cv::rectangle(image, cv::Point(kLeft, kTop), cv::Point(kLeft + plot_w, kTop + plot_h), kBlack, 1);
  const int label_w = cv::getTextSize(x_label, font, 0.5, 1, nullptr).width;
  cv::putText(image, x_label, {kLeft + (plot_w - label_w) / 2, kHeight - 14}, font, 0.5, kBlack, 1, cv::LINE_AA);
  cv::putText(image, title, {kLeft, 24}, font, 0.6, kBlack, 1, cv::LINE_AA);

  int legend_x = kLeft;
  for (const PlotSeries& s : series) {
    std::vector<cv::Point> run;
    auto flush = [&]() {
      if (run.size() > 1) cv::polylines(image, run, false, s.color_bgr, 2, cv::LINE_AA);
      run.clear();
    };
    for (std::size_t i = 0; i < xs.size(); ++i) {
      if (!std::isfinite(s.values[i])) {
        flush();
        continue;
      }
      const cv::Point p(x_of(xs[i]), y_of(s.values[i]));
      cv::circle(image, p, 4, s.color_bgr, -1, cv::LINE_AA);
      run.push_back(p);
    }
    flush();
    cv::line(image, {legend_x, 44}, {legend_x + 20, 44}, s.color_bgr, 2, cv::LINE_AA);
    cv::putText(image, s.name, {legend_x + 26, 49}, font, 0.5, s.color_bgr, 1, cv::LINE_AA);
    legend_x += 40 + cv::getTextSize(s.name, font, 0.5, 1, nullptr).width;
  }
  return image;
}

}  // namespace radar4d::render
