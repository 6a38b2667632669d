#include "render/golden/image_compare.hpp"

#include "infer/io/png_codec.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "core/atomic_file.hpp"
#include "core/thermal_display.hpp"

namespace radar4d::render {
namespace {

namespace fs = std::filesystem;

// zlib level, pinned (the same as labels.png): the bytes must not follow OpenCV's default.
constexpr int kPngCompressionLevel = 6;

// The thermal display span (core/thermal_display.hpp, 10–40 °C) in 0.01 K counts.
constexpr double kThermalLowCounts = 100.0 * (kThermalSpanMinC + kZeroCelsiusK);
constexpr double kThermalHighCounts = 100.0 * (kThermalSpanMaxC + kZeroCelsiusK);

// Label ids, BGR: red, green, blue, yellow, magenta, cyan, orange, white.
const std::array<cv::Vec3b, 8> kLabelPalette = {
    cv::Vec3b(40, 40, 230), cv::Vec3b(60, 200, 60),  cv::Vec3b(230, 110, 30), cv::Vec3b(30, 220, 240),
    cv::Vec3b(220, 60, 220), cv::Vec3b(230, 220, 40), cv::Vec3b(20, 140, 255), cv::Vec3b(255, 255, 255)};

bool supported(const cv::Mat& image) {
  return !image.empty() && ((image.depth() == CV_8U && (image.channels() == 1 || image.channels() == 3 ||
                                                         image.channels() == 4)) ||
                            (image.depth() == CV_16U && image.channels() == 1));
}

std::string type_name(const cv::Mat& image) {
  const std::string depth = image.depth() == CV_8U ? "8U" : image.depth() == CV_16U ? "16U" : "depth" + std::to_string(image.depth());
  return depth + "C" + std::to_string(image.channels());
}

std::string shape_of(const cv::Mat& image) {
  if (image.empty()) return "empty";
  return std::to_string(image.cols) + "x" + std::to_string(image.rows) + " " + type_name(image);
}

std::string number(double value, int precision = 4) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", precision, value);
  return text;
}

bool pixels_equal(const cv::Mat& a, const cv::Mat& b) {
  const size_t row_bytes = static_cast<size_t>(a.cols) * a.elemSize();
  for (int v = 0; v < a.rows; ++v) {
    if (std::memcmp(a.ptr(v), b.ptr(v), row_bytes) != 0) return false;
  }
  return true;
}

// Per pixel, the largest channel difference, in counts (CV_32F, one channel).
cv::Mat largest_channel_difference(const cv::Mat& expected, const cv::Mat& actual) {
  cv::Mat e, a, d;
  expected.convertTo(e, CV_32F);
  actual.convertTo(a, CV_32F);
  cv::absdiff(e, a, d);
  if (d.channels() == 1) return d;
  std::vector<cv::Mat> channels;
  cv::split(d, channels);
  cv::Mat largest = channels[0];
  for (size_t c = 1; c < channels.size(); ++c) largest = cv::max(largest, channels[c]);
  return largest;
}

// A difference in counts, in display levels (0–255) of `mapping` (see diff_image).
double display_levels(double counts, int depth, Display16 mapping) {
  if (depth != CV_16U) return counts;
  switch (mapping) {
    case Display16::kLabelIds: return counts > 0 ? 255.0 : 0.0;
    case Display16::kCentikelvin: return counts * 255.0 / (kThermalHighCounts - kThermalLowCounts);
    case Display16::kRaw16: return counts / 256.0;
  }
  return counts;
}

cv::Mat3b caption_bar(int width, const std::vector<std::pair<int, std::string>>& captions) {
  cv::Mat3b bar(18, width, cv::Vec3b(32, 32, 32));
  for (const auto& [x, text] : captions) {
    cv::putText(bar, text, cv::Point(x + 4, 13), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(235, 235, 235), 1, cv::LINE_8);
  }
  return bar;
}

cv::Mat3b pad_to_height(const cv::Mat3b& image, int rows) {
  if (image.rows >= rows) return image;
  cv::Mat3b padded(rows, image.cols, cv::Vec3b(0, 0, 0));
  image.copyTo(padded(cv::Rect(0, 0, image.cols, image.rows)));
  return padded;
}

cv::Mat3b message_panel(int cols, int rows, const std::string& text) {
  cv::Mat3b panel(std::max(rows, 40), std::max(cols, 160), cv::Vec3b(48, 48, 48));
  cv::putText(panel, text, cv::Point(6, panel.rows / 2), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(80, 80, 255), 1,
              cv::LINE_8);
  return panel;
}

void write_bytes(const fs::path& file, const std::vector<std::uint8_t>& bytes) {
  write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace

std::string CompareResult::outcome_name() const {
  switch (outcome) {
    case Outcome::kIdentical: return "identical";
    case Outcome::kWithinTolerance: return "within tolerance";
    case Outcome::kDifferent: return "different";
    case Outcome::kMismatch: return "mismatch";
  }
  return "?";
}

std::string CompareResult::summary() const {
  if (outcome == Outcome::kIdentical) return "identical " + expected_shape;
  if (outcome == Outcome::kMismatch) return reason;
  std::string text = std::to_string(differing_pixels) + " of " + std::to_string(pixels) + " px differ by more than " +
                     number(threshold) + " (" + number(100.0 * fraction) + " %, allowed " + number(100.0 * max_fraction) +
                     " %), " + std::to_string(changed_pixels) + " changed, rms " + number(rms) + ", max " + number(max_diff);
  if (max_rms) text += " (rms allowed " + number(*max_rms) + ")";
  return text;
}

CompareResult compare_images(const cv::Mat& expected, const cv::Mat& actual, const Tolerance& tolerance) {
  CompareResult r;
  r.expected_shape = shape_of(expected);
  r.actual_shape = shape_of(actual);
  r.threshold = tolerance.threshold_for(expected.depth());
  r.max_fraction = tolerance.max_fraction;
  r.max_rms = tolerance.max_rms;
  r.tolerance_reason = tolerance.reason;
  r.pixels = static_cast<std::int64_t>(expected.total());
  if (!supported(expected) || !supported(actual)) {
    r.outcome = CompareResult::Outcome::kMismatch;
    r.reason = "unsupported image type (expected " + r.expected_shape + ", actual " + r.actual_shape +
               "; supported: 8-bit with 1, 3 or 4 channels, 16-bit single-channel)";
    return r;
  }
  if (expected.size() != actual.size()) {
    r.outcome = CompareResult::Outcome::kMismatch;
    r.reason = "size differs: expected " + r.expected_shape + ", actual " + r.actual_shape;
    return r;
  }
  if (expected.type() != actual.type()) {
    r.outcome = CompareResult::Outcome::kMismatch;
    r.reason = "pixel type differs: expected " + r.expected_shape + ", actual " + r.actual_shape;
    return r;
  }
  // Stage 1.
  if (pixels_equal(expected, actual)) {
    r.outcome = CompareResult::Outcome::kIdentical;
    return r;
  }
  // Stage 2.
  cv::Mat e, a, d;
  expected.convertTo(e, CV_64F);
  actual.convertTo(a, CV_64F);
  cv::absdiff(e, a, d);
  const double sum_sq = d.reshape(1).dot(d.reshape(1));
  r.rms = std::sqrt(sum_sq / static_cast<double>(d.total() * static_cast<size_t>(d.channels())));
  const cv::Mat largest = largest_channel_difference(expected, actual);
  double max_diff = 0.0;
  cv::minMaxLoc(largest, nullptr, &max_diff);
  r.max_diff = max_diff;
  r.changed_pixels = cv::countNonZero(largest > 0.0);
  r.differing_pixels = cv::countNonZero(largest > r.threshold);
  r.fraction = r.pixels > 0 ? static_cast<double>(r.differing_pixels) / static_cast<double>(r.pixels) : 0.0;
  std::string why;
  if (r.fraction > r.max_fraction) {
    why = std::to_string(r.differing_pixels) + " of " + std::to_string(r.pixels) + " px differ by more than " +
          number(r.threshold) + " (" + number(100.0 * r.fraction) + " % > " + number(100.0 * r.max_fraction) + " %)";
  }
  if (r.max_rms && r.rms > *r.max_rms) {
    if (!why.empty()) why += "; ";
    why += "rms " + number(r.rms) + " > " + number(*r.max_rms);
  }
  r.outcome = why.empty() ? CompareResult::Outcome::kWithinTolerance : CompareResult::Outcome::kDifferent;
  r.reason = why;
  return r;
}

cv::Mat decode_png(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  infer::check_png_structure(what, bytes);  // InputError is a runtime_error: "<what>: ..."
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) throw std::runtime_error(what + ": corrupt or truncated PNG");
  if (!supported(image)) {
    throw std::runtime_error(what + ": PNG decodes to " + shape_of(image) +
                             ", expected 8-bit with 1, 3 or 4 channels or 16-bit single-channel");
  }
  return image;
}

std::vector<std::uint8_t> read_file_bytes(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw std::runtime_error(file.string() + ": no such file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open for reading");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(file.string() + ": cannot read");
  return bytes;
}

cv::Mat read_png(const fs::path& file) { return decode_png(read_file_bytes(file), file.string()); }

std::vector<std::uint8_t> encode_png(const cv::Mat& image) {
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", image, png, {cv::IMWRITE_PNG_COMPRESSION, kPngCompressionLevel})) {
    throw std::runtime_error("cannot encode a " + shape_of(image) + " image as PNG");
  }
  return png;
}

cv::Mat3b display_image(const cv::Mat& image, Display16 mapping) {
  cv::Mat3b out(image.rows, image.cols);
  if (image.depth() == CV_8U) {
    if (image.channels() == 3) return image.clone();
    cv::cvtColor(image, out, image.channels() == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGRA2BGR);
    return out;
  }
  if (image.type() != CV_16UC1) throw std::invalid_argument("display_image: unsupported type " + shape_of(image));
  for (int v = 0; v < image.rows; ++v) {
    const auto* in = image.ptr<std::uint16_t>(v);
    auto* px = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < image.cols; ++u) {
      const std::uint16_t value = in[u];
      switch (mapping) {
        case Display16::kLabelIds:
          px[u] = value == 0 ? cv::Vec3b(0, 0, 0) : kLabelPalette[(value - 1u) % kLabelPalette.size()];
          break;
        case Display16::kCentikelvin: {
          if (value == 0) {
            px[u] = cv::Vec3b(160, 0, 0);
            break;
          }
          const std::uint8_t g = thermal_display_grey(static_cast<double>(value) / 100.0 - kZeroCelsiusK);
          px[u] = cv::Vec3b(g, g, g);
          break;
        }
        case Display16::kRaw16: {
          const auto g = static_cast<std::uint8_t>(value >> 8);
          px[u] = cv::Vec3b(g, g, g);
          break;
        }
      }
    }
  }
  return out;
}

cv::Mat3b diff_image(const cv::Mat& expected, const cv::Mat& actual, double threshold, Display16 mapping) {
  if (expected.size() != actual.size() || expected.type() != actual.type()) {
    throw std::invalid_argument("diff_image: " + shape_of(expected) + " against " + shape_of(actual));
  }
  cv::Mat grey;
  cv::cvtColor(display_image(expected, mapping), grey, cv::COLOR_BGR2GRAY);
  const cv::Mat largest = largest_channel_difference(expected, actual);
  cv::Mat3b out(expected.rows, expected.cols);
  const cv::Vec3d red(0, 0, 255);
  for (int v = 0; v < out.rows; ++v) {
    const auto* g = grey.ptr<std::uint8_t>(v);
    const auto* d = largest.ptr<float>(v);
    auto* px = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < out.cols; ++u) {
      const double faded = 170.0 + g[u] / 3.0;
      if (d[u] <= 0.0f) {
        const auto f = static_cast<std::uint8_t>(std::lround(faded));
        px[u] = cv::Vec3b(f, f, f);
        continue;
      }
      double alpha = std::clamp(10.0 * display_levels(d[u], expected.depth(), mapping) / 255.0, 0.35, 1.0);
      if (d[u] > threshold) alpha = 1.0;
      const cv::Vec3d mixed = (1.0 - alpha) * cv::Vec3d(faded, faded, faded) + alpha * red;
      px[u] = cv::Vec3b(static_cast<std::uint8_t>(std::lround(mixed[0])), static_cast<std::uint8_t>(std::lround(mixed[1])),
                        static_cast<std::uint8_t>(std::lround(mixed[2])));
    }
  }
  return out;
}

std::string metrics_json(const CompareResult& result, const Fingerprint& fingerprint, const std::string& case_name) {
  nlohmann::ordered_json j;
  j["case"] = case_name;
  j["passed"] = result.passed();
  j["outcome"] = result.outcome_name();
  j["reason"] = result.reason;
  j["expected"] = result.expected_shape;
  j["actual"] = result.actual_shape;
  j["pixels"] = result.pixels;
  j["differing_pixels"] = result.differing_pixels;
  j["changed_pixels"] = result.changed_pixels;
  j["fraction"] = result.fraction;
  j["rms"] = result.rms;
  j["max_diff"] = result.max_diff;
  nlohmann::ordered_json t;
  t["threshold"] = result.threshold;
  t["max_fraction"] = result.max_fraction;
  t["max_rms"] = result.max_rms ? nlohmann::ordered_json(*result.max_rms) : nlohmann::ordered_json(nullptr);
  t["reason"] = result.tolerance_reason;
  j["tolerance"] = t;
  nlohmann::ordered_json f = nlohmann::ordered_json::object();
  for (const auto& [key, value] : fingerprint) f[key] = value;
  j["fingerprint"] = f;
  return j.dump(2) + "\n";
}

Artifacts write_failure_artifacts(const fs::path& folder, const std::vector<std::uint8_t>& expected_png,
                                  const std::vector<std::uint8_t>& actual_png, const CompareResult& result,
                                  Display16 mapping, const Fingerprint& fingerprint, const std::string& case_name) {
  Artifacts out;
  out.folder = folder;
  out.actual = folder / "actual.png";
  out.expected = folder / "expected.png";
  out.diff = folder / "diff.png";
  out.compare = folder / "compare.png";
  out.metrics = folder / "metrics.json";
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw std::runtime_error("cannot create artifacts folder " + folder.string() + ": " + ec.message());
  for (const auto& stale : {out.actual, out.expected, out.diff, out.compare}) fs::remove(stale, ec);

  write_bytes(out.actual, actual_png);
  cv::Mat actual = decode_png(actual_png, "actual image");
  const cv::Mat3b actual_view = display_image(actual, mapping);
  if (expected_png.empty()) {
    out.expected.clear();
    out.diff.clear();
    out.compare.clear();
  } else {
    write_bytes(out.expected, expected_png);
    const cv::Mat expected = decode_png(expected_png, "expected image");
    const cv::Mat3b expected_view = display_image(expected, mapping);
    cv::Mat3b diff;
    if (expected.size() == actual.size() && expected.type() == actual.type()) {
      diff = diff_image(expected, actual, result.threshold, mapping);
    } else {
      diff = message_panel(expected.cols, expected.rows, result.outcome == CompareResult::Outcome::kMismatch
                                                             ? "cannot diff: " + result.actual_shape
                                                             : "cannot diff");
    }
    write_bytes(out.diff, encode_png(diff));
    const int rows = std::max({expected_view.rows, diff.rows, actual_view.rows});
    cv::Mat3b strip;
    cv::hconcat(std::vector<cv::Mat>{pad_to_height(expected_view, rows), pad_to_height(diff, rows),
                                     pad_to_height(actual_view, rows)},
                strip);
    const cv::Mat3b bar = caption_bar(strip.cols, {{0, "expected"},
                                                   {expected_view.cols, "diff x10"},
                                                   {expected_view.cols + diff.cols, "actual"}});
    cv::Mat3b compare;
    cv::vconcat(bar, strip, compare);
    write_bytes(out.compare, encode_png(compare));
  }
  write_file_atomically(out.metrics, metrics_json(result, fingerprint, case_name));
  return out;
}

}  // namespace radar4d::render
