// A line plot of fractions (metrics in [0, 1]) against a swept value, for `radar4d stress`
// reports: one polyline with marks per series, a y axis from 0 to 1, x ticks at the swept
// values (their text as given). White background, Hershey text; the same inputs give the same
// bytes.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace radar4d::render {

struct PlotSeries {
  std::string name;
  std::vector<double> values;  // one per x, in [0, 1]; NaN leaves a gap
  cv::Scalar color_bgr;
};

// std::invalid_argument when there is no x or a series' length differs from the x count.
cv::Mat3b metric_plot(const std::string& title, const std::string& x_label, const std::vector<double>& xs,
                      const std::vector<std::string>& x_ticks, const std::vector<PlotSeries>& series);

}  // namespace radar4d::render
