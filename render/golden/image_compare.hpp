// Golden-image comparison (rendering-and-golden.md, "Golden-image regression tests"): two
// stages over decoded pixels, never over PNG bytes, and the artifacts a failure leaves behind.
// OpenCV only: nothing here needs a GL context.
//
// Images are 8-bit (1, 3 or 4 channels: camera and figure panels) or 16-bit single-channel
// (labels.png: person ids; thermal.png: 0.01 K per count). Differences are measured in the
// image's own counts: 1/255 of full scale for 8-bit images, one id or 0.01 K for 16-bit ones.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace radar4d::render {

// Per-case tolerance of stage 2. A pixel differs when its largest channel difference exceeds
// threshold; the case fails when more than max_fraction of its pixels differ or, when max_rms is
// set, when the RMS of all channel differences exceeds it.
struct Tolerance {
  // Counts: unset means the default, 2 (2/255) for 8-bit images and 0 for 16-bit images.
  std::optional<double> threshold;
  double max_fraction = 0.0;          // of all pixels, in [0, 1]
  std::optional<double> max_rms;      // counts, over every channel of every pixel
  std::string reason;                 // why the case is not exact (empty when it is)

  static constexpr double kDefaultThreshold8 = 2.0;
  static constexpr double kDefaultThreshold16 = 0.0;
  double threshold_for(int depth) const {
    return threshold.value_or(depth == CV_16U ? kDefaultThreshold16 : kDefaultThreshold8);
  }
};

struct CompareResult {
  enum class Outcome {
    kIdentical,     // stage 1: the decoded pixel buffers are equal (the file bytes may differ)
    kWithinTolerance,  // stage 2 passed
    kDifferent,     // stage 2 failed
    kMismatch,      // size, depth or channel count differ: nothing to compare pixel by pixel
  };
  Outcome outcome = Outcome::kMismatch;
  std::string reason;                 // why it failed; empty on a pass
  std::int64_t pixels = 0;            // of the expected image
  std::int64_t differing_pixels = 0;  // largest channel difference > threshold
  std::int64_t changed_pixels = 0;    // any difference at all
  double fraction = 0.0;              // differing_pixels / pixels
  double rms = 0.0;                   // counts
  double max_diff = 0.0;              // counts, largest channel difference anywhere
  double threshold = 0.0;             // the thresholds that were applied
  double max_fraction = 0.0;
  std::optional<double> max_rms;
  std::string tolerance_reason;
  std::string expected_shape;         // "320x256 8UC3"
  std::string actual_shape;

  bool passed() const { return outcome == Outcome::kIdentical || outcome == Outcome::kWithinTolerance; }
  // "identical", "within tolerance", "different", "mismatch".
  std::string outcome_name() const;
  // One line: "identical 320x256 8UC3" or "1234 of 81920 px differ (1.51 % > 0 %), rms 3.2, max 255".
  std::string summary() const;
};

// Stage 1 then stage 2. Both images as decoded (cv::IMREAD_UNCHANGED), any supported type.
CompareResult compare_images(const cv::Mat& expected, const cv::Mat& actual, const Tolerance& tolerance);

// A PNG decoded as it is stored (cv::IMREAD_UNCHANGED; OpenCV gives BGR channel order).
// std::runtime_error naming `what` when the bytes are not a PNG, are corrupt, or decode to a
// type other than 8-bit 1/3/4 channels or 16-bit single-channel.
cv::Mat decode_png(const std::vector<std::uint8_t>& bytes, const std::string& what);
cv::Mat read_png(const std::filesystem::path& file);
// PNG bytes at a pinned zlib level, so the bytes do not follow OpenCV's default.
std::vector<std::uint8_t> encode_png(const cv::Mat& image);
std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& file);

// How a 16-bit image is shown in the artifacts. The mapping is fixed per kind, never
// normalised per image, so two failures of one case look alike:
// - kLabelIds: id 0 black; id k > 0 the colour kLabelPalette[(k - 1) % 8] (a fixed table of
//   eight saturated colours), so one id off is a different colour, not a shade.
// - kCentikelvin (thermal, 0.01 K per count): the thermal panel's fixed white-hot grey
//   (core/thermal_display.hpp), linear from 10 °C (28315 counts) black to 40 °C (31315 counts)
//   white, clamped outside; 0 (no data) shown dark blue.
// - kRaw16: grey = count / 256 (the high byte).
// 8-bit images are shown as they are (1 channel as grey, 4 channels without alpha).
enum class Display16 { kRaw16, kLabelIds, kCentikelvin };

// An 8-bit BGR image for people to look at (see Display16).
cv::Mat3b display_image(const cv::Mat& image, Display16 mapping);

// The difference, visible: a faded grey copy of expected (grey 170 + g / 3, g the display grey
// of expected) with each changed pixel painted red, with opacity 10 × its largest channel
// difference in display levels / 255, at least 0.35 so a one-count change still shows.
// Pixels beyond the threshold are fully red. Same size as expected; actual must match it.
cv::Mat3b diff_image(const cv::Mat& expected, const cv::Mat& actual, double threshold, Display16 mapping);

// What every result records: libraries and renderer that made the image ("gl", "embree",
// "opencv", "assimp", "libtorch").
using Fingerprint = std::map<std::string, std::string>;

// The failure artifacts of one case, written into `folder` (created; the image files in it
// replaced): actual.png and expected.png (the bytes compared, as they were), diff.png,
// compare.png (expected | diff | actual, display images side by side, 3 panels wide) and
// metrics.json. When the two images cannot be compared pixel by pixel, the diff panel says so.
// The expected bytes may be empty (no expected image yet): then only actual is written.
struct Artifacts {
  std::filesystem::path folder;
  std::filesystem::path actual, expected, diff, compare, metrics;
};
Artifacts write_failure_artifacts(const std::filesystem::path& folder, const std::vector<std::uint8_t>& expected_png,
                                  const std::vector<std::uint8_t>& actual_png, const CompareResult& result,
                                  Display16 mapping, const Fingerprint& fingerprint, const std::string& case_name);

// metrics.json alone (a pass writes only this): the result, its thresholds and the fingerprint.
std::string metrics_json(const CompareResult& result, const Fingerprint& fingerprint, const std::string& case_name);

}  // namespace radar4d::render
