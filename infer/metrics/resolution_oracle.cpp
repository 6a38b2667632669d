#include "infer/metrics/resolution_oracle.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "infer/dataset/dataset4d.hpp"

namespace radar4d::infer {

struct ResolutionOracle::Geometry {
  ImageSize thermal;
  std::vector<int> cell_of_pixel;       // per mask pixel, row-major: e · 44 + a
  std::vector<double> pixels_in_cell;   // per raw EA cell
};

namespace {

constexpr std::size_t kMaskPixels = static_cast<std::size_t>(kMaskSize) * kMaskSize;
constexpr int kSquare = 512;  // the labels' intermediate square (dataset4d.hpp)

// OpenCV's INTER_NEAREST source index for destination index x: floor(x · src / dst), at most src − 1.
int nearest_source(int x, int src, int dst) {
  const int s = static_cast<int>(std::floor(x * (static_cast<double>(src) / dst)));
  return s < src - 1 ? s : src - 1;
}

}  // namespace

ResolutionOracle::ResolutionOracle(ImageSize thermal) {
  if (thermal.width_px < 2 || thermal.height_px < 2) {
    throw std::invalid_argument("ResolutionOracle: image " + std::to_string(thermal.width_px) + " x " +
                                std::to_string(thermal.height_px) + " is smaller than 2 x 2");
  }
  auto geometry = std::make_shared<Geometry>();
  geometry->thermal = thermal;
  geometry->cell_of_pixel.resize(kMaskPixels);
  geometry->pixels_in_cell.assign(static_cast<std::size_t>(kElevationBins) * kAzimuthBins, 0.0);
  for (int r = 0; r < kMaskSize; ++r) {
    const int v = nearest_source(nearest_source(r, kSquare, kMaskSize), thermal.height_px, kSquare);
    // The spec's binning of a point at (u, v); u and v are whole pixels here, so inside [0, W − 1].
    const int e = static_cast<int>(std::nearbyint(v * static_cast<double>(kElevationBins - 1) / (thermal.height_px - 1)));
    for (int c = 0; c < kMaskSize; ++c) {
      const int u = nearest_source(nearest_source(c, kSquare, kMaskSize), thermal.width_px, kSquare);
      const int a = static_cast<int>(std::nearbyint(u * static_cast<double>(kAzimuthBins - 1) / (thermal.width_px - 1)));
      const int cell = e * kAzimuthBins + a;
      geometry->cell_of_pixel[static_cast<std::size_t>(r) * kMaskSize + c] = cell;
      geometry->pixels_in_cell[static_cast<std::size_t>(cell)] += 1;
    }
  }
  geometry_ = std::move(geometry);
  for (ConfusionMatrix& m : matrices_) m = ConfusionMatrix(2);
}

Grid ResolutionOracle::cell_fractions(std::span<const std::uint8_t> truth) const {
  if (truth.size() != kMaskPixels) {
    throw std::invalid_argument("ResolutionOracle: a mask of " + std::to_string(truth.size()) + " labels, expected " +
                                std::to_string(kMaskPixels));
  }
  Grid fraction(kElevationBins, kAzimuthBins);
  for (std::size_t i = 0; i < kMaskPixels; ++i) {
    if (truth[i] > 1) throw std::invalid_argument("ResolutionOracle: label outside [0, 2)");
    fraction.values[static_cast<std::size_t>(geometry_->cell_of_pixel[i])] += truth[i];
  }
  for (std::size_t k = 0; k < fraction.values.size(); ++k) {
    const double pixels = geometry_->pixels_in_cell[k];
    fraction.values[k] = pixels > 0 ? fraction.values[k] / pixels : 0.0;
  }
  return fraction;
}

Grid ResolutionOracle::upsampled_fractions(std::span<const std::uint8_t> truth) const {
  return resize_linear(cell_fractions(truth), {kMaskSize, kMaskSize});
}

void ResolutionOracle::add(std::span<const std::uint8_t> truth) {
  const std::vector<double> up = upsampled_fractions(truth).values;
  std::vector<std::uint8_t> predicted(kMaskPixels);
  for (std::size_t t = 0; t < kThresholds.size(); ++t) {
    for (std::size_t i = 0; i < kMaskPixels; ++i) predicted[i] = up[i] >= kThresholds[t];
    matrices_[t].add(truth, predicted);
  }
}

void ResolutionOracle::add(const ResolutionOracle& other) {
  const ImageSize a = geometry_->thermal, b = other.geometry_->thermal;
  if (a.width_px != b.width_px || a.height_px != b.height_px) {
    throw std::invalid_argument("ResolutionOracle: adding an oracle of another image size");
  }
  for (std::size_t t = 0; t < kThresholds.size(); ++t) matrices_[t].add(other.matrices_[t]);
}

ResolutionOracle::Best ResolutionOracle::best() const {
  Best best{kThresholds[0], matrices_[0].metrics(1)};
  for (std::size_t t = 1; t < kThresholds.size(); ++t) {
    const ClassMetrics m = matrices_[t].metrics(1);
    if (m.dice > best.person.dice) best = {kThresholds[t], m};
  }
  return best;
}

nlohmann::json to_json(const ResolutionOracle::Best& best) {
  return {{"threshold", best.threshold}, {"person", to_json(best.person)}};
}

}  // namespace radar4d::infer
