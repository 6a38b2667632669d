// The two-stage golden comparison on small synthetic images with known answers, the failure
// artifacts, and the strict case.yaml reader.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error.hpp"
#include "render/golden/golden_case.hpp"
#include "render/golden/image_compare.hpp"
#include "tests/support/test_support.hpp"

namespace radar4d::render {
namespace {

using radar4d::testing::TempDir;
using radar4d::testing::write_text;
namespace fs = std::filesystem;

cv::Mat3b gradient(int w = 32, int h = 24) {
  cv::Mat3b image(h, w);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) image(v, u) = cv::Vec3b(static_cast<uchar>(8 * u), static_cast<uchar>(10 * v), 128);
  }
  return image;
}

cv::Mat1w thermal(int w = 32, int h = 24) {
  cv::Mat1w image(h, w, static_cast<std::uint16_t>(29315));  // 20 °C
  image(cv::Rect(10, 5, 6, 12)).setTo(30965);                  // a 36.5 °C person
  return image;
}

TEST(ImageCompare, EqualPixelsPassStageOne) {
  const cv::Mat3b a = gradient();
  const CompareResult r = compare_images(a, a.clone(), Tolerance{});
  EXPECT_EQ(r.outcome, CompareResult::Outcome::kIdentical);
  EXPECT_TRUE(r.passed());
  EXPECT_EQ(r.differing_pixels, 0);
  const cv::Mat1w t = thermal();
  EXPECT_EQ(compare_images(t, t.clone(), Tolerance{}).outcome, CompareResult::Outcome::kIdentical);
}

TEST(ImageCompare, DifferentBytesSamePixelsPassStageOne) {
  const cv::Mat3b a = gradient();
  std::vector<uchar> fast, small;
  cv::imencode(".png", a, fast, {cv::IMWRITE_PNG_COMPRESSION, 0});
  cv::imencode(".png", a, small, {cv::IMWRITE_PNG_COMPRESSION, 9});
  ASSERT_NE(fast, small);
  const CompareResult r = compare_images(decode_png(fast, "a"), decode_png(small, "b"), Tolerance{});
  EXPECT_EQ(r.outcome, CompareResult::Outcome::kIdentical);
}

TEST(ImageCompare, EightBitDefaultThresholdIsTwoLevels) {
  const cv::Mat3b a = gradient();
  cv::Mat3b b = a.clone();
  b(3, 4)[1] += 2;  // within 2/255: tolerated, but stage 1 no longer passes
  CompareResult r = compare_images(a, b, Tolerance{});
  EXPECT_EQ(r.outcome, CompareResult::Outcome::kWithinTolerance);
  EXPECT_EQ(r.changed_pixels, 1);
  EXPECT_EQ(r.differing_pixels, 0);
  EXPECT_DOUBLE_EQ(r.max_diff, 2.0);
  EXPECT_DOUBLE_EQ(r.threshold, 2.0);

  b(5, 6)[2] += 3;  // beyond: fails at the default max_fraction of 0
  r = compare_images(a, b, Tolerance{});
  EXPECT_EQ(r.outcome, CompareResult::Outcome::kDifferent);
  EXPECT_EQ(r.differing_pixels, 1);
  EXPECT_NEAR(r.fraction, 1.0 / (32 * 24), 1e-12);
  EXPECT_NE(r.reason.find("1 of 768 px"), std::string::npos) << r.reason;

  Tolerance exact;
  exact.threshold = 0;
  EXPECT_EQ(compare_images(a, b, exact).differing_pixels, 2);
}

TEST(ImageCompare, MaxFractionAllowsThatManyPixels) {
  const cv::Mat3b a = gradient();
  cv::Mat3b b = a.clone();
  b(cv::Rect(0, 0, 4, 2)).setTo(cv::Vec3b(255, 255, 255));  // 8 of 768 px
  Tolerance t;
  t.max_fraction = 8.0 / 768.0;
  EXPECT_TRUE(compare_images(a, b, t).passed());
  t.max_fraction = 7.0 / 768.0;
  EXPECT_FALSE(compare_images(a, b, t).passed());
}

TEST(ImageCompare, RmsBound) {
  const cv::Mat3b a = gradient();
  cv::Mat3b b = a.clone();
  b(0, 0) = cv::Vec3b(a(0, 0)[0] + 2, a(0, 0)[1] + 2, a(0, 0)[2] + 2);
  Tolerance t;
  const double rms = std::sqrt(3 * 4.0 / (768 * 3));
  EXPECT_NEAR(compare_images(a, b, t).rms, rms, 1e-12);
  t.max_rms = rms * 1.01;
  EXPECT_TRUE(compare_images(a, b, t).passed());
  t.max_rms = rms * 0.99;
  const CompareResult r = compare_images(a, b, t);
  EXPECT_FALSE(r.passed());
  EXPECT_NE(r.reason.find("rms"), std::string::npos);
}

TEST(ImageCompare, SixteenBitIsExactByDefaultAndCountsInItsOwnUnits) {
  const cv::Mat1w a = thermal();
  cv::Mat1w b = a.clone();
  b(0, 0) += 1;  // 0.01 K
  CompareResult r = compare_images(a, b, Tolerance{});
  EXPECT_EQ(r.outcome, CompareResult::Outcome::kDifferent);
  EXPECT_DOUBLE_EQ(r.threshold, 0.0);
  EXPECT_DOUBLE_EQ(r.max_diff, 1.0);
  Tolerance within_hundredth;
  within_hundredth.threshold = 1;
  within_hundredth.reason = "test";
  EXPECT_TRUE(compare_images(a, b, within_hundredth).passed());
  b(1, 1) += 50;  // 0.5 K
  r = compare_images(a, b, within_hundredth);
  EXPECT_FALSE(r.passed());
  EXPECT_DOUBLE_EQ(r.max_diff, 50.0);
}

TEST(ImageCompare, SizeAndTypeMismatchFailWithAReason) {
  const cv::Mat3b a = gradient(32, 24);
  CompareResult r = compare_images(a, gradient(32, 25), Tolerance{});
  EXPECT_EQ(r.outcome, CompareResult::Outcome::kMismatch);
  EXPECT_FALSE(r.passed());
  EXPECT_EQ(r.reason, "size differs: expected 32x24 8UC3, actual 32x25 8UC3");
  cv::Mat1w w(24, 32, static_cast<std::uint16_t>(0));
  r = compare_images(a, w, Tolerance{});
  EXPECT_EQ(r.outcome, CompareResult::Outcome::kMismatch);
  EXPECT_EQ(r.reason, "pixel type differs: expected 32x24 8UC3, actual 32x24 16UC1");
}

TEST(ImageCompare, DecodeRejectsWhatIsNotAPng) {
  EXPECT_THROW(decode_png({1, 2, 3}, "x"), std::runtime_error);
  std::vector<std::uint8_t> png = encode_png(gradient());
  png.resize(png.size() / 2);
  EXPECT_THROW(decode_png(png, "x"), std::runtime_error);
}

TEST(ImageCompare, FailureArtifacts) {
  TempDir dir;
  const cv::Mat3b a = gradient();
  cv::Mat3b b = a.clone();
  b(cv::Rect(4, 4, 4, 4)).setTo(cv::Vec3b(0, 0, 0));
  const CompareResult r = compare_images(a, b, Tolerance{});
  ASSERT_FALSE(r.passed());
  const Fingerprint fp = {{"opencv", CV_VERSION}, {"gl", "test"}};
  const Artifacts out = write_failure_artifacts(dir / "case", encode_png(a), encode_png(b), r, Display16::kRaw16, fp, "case");
  for (const auto& file : {out.actual, out.expected, out.diff, out.compare, out.metrics}) {
    EXPECT_TRUE(fs::is_regular_file(file)) << file;
  }
  const cv::Mat compare = read_png(out.compare);
  EXPECT_EQ(compare.cols, 3 * a.cols);  // expected | diff | actual
  EXPECT_GE(compare.rows, a.rows);
  const cv::Mat diff = read_png(out.diff);
  ASSERT_EQ(diff.size(), a.size());
  // Changed pixels are red, the rest a faded grey copy of expected.
  EXPECT_EQ(diff.at<cv::Vec3b>(5, 5), cv::Vec3b(0, 0, 255));
  const cv::Vec3b faded = diff.at<cv::Vec3b>(20, 20);
  EXPECT_EQ(faded[0], faded[1]);
  EXPECT_GE(faded[0], 170);
  // The middle panel of compare.png is diff.png.
  const int bar = compare.rows - a.rows;
  EXPECT_EQ(compare.at<cv::Vec3b>(bar + 5, a.cols + 5), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(compare.at<cv::Vec3b>(bar + 5, 2 * a.cols + 5), cv::Vec3b(0, 0, 0));  // actual

  const auto metrics = nlohmann::json::parse(radar4d::testing::read_text(out.metrics));
  EXPECT_EQ(metrics["passed"], false);
  EXPECT_EQ(metrics["differing_pixels"], 16);
  EXPECT_NEAR(metrics["fraction"].get<double>(), 16.0 / 768, 1e-12);
  EXPECT_EQ(metrics["max_diff"], 128.0);
  EXPECT_EQ(metrics["tolerance"]["threshold"], 2.0);
  EXPECT_EQ(metrics["tolerance"]["max_fraction"], 0.0);
  EXPECT_TRUE(metrics["tolerance"]["max_rms"].is_null());
  EXPECT_EQ(metrics["fingerprint"]["opencv"], CV_VERSION);
  // The bytes compared are kept as they were.
  EXPECT_EQ(radar4d::testing::read_text(out.actual).size(), encode_png(b).size());
}

TEST(ImageCompare, MismatchArtifactsStillShowBothImages) {
  TempDir dir;
  const cv::Mat3b a = gradient(32, 24), b = gradient(40, 30);
  const CompareResult r = compare_images(a, b, Tolerance{});
  const Artifacts out = write_failure_artifacts(dir / "case", encode_png(a), encode_png(b), r, Display16::kRaw16, {}, "case");
  const cv::Mat compare = read_png(out.compare);
  EXPECT_GE(compare.rows, 30);
  EXPECT_TRUE(fs::is_regular_file(out.metrics));
}

TEST(ImageCompare, SixteenBitDisplayMappingsAreFixed) {
  cv::Mat1w labels(1, 4);
  labels << 0, 1, 2, 9;
  const cv::Mat3b shown = display_image(labels, Display16::kLabelIds);
  EXPECT_EQ(shown(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_NE(shown(0, 1), shown(0, 2));
  EXPECT_EQ(shown(0, 3), shown(0, 1));  // the palette repeats every eight ids

  cv::Mat1w kelvin(1, 4);
  kelvin << 28315, 29815, 31315, 40000;  // 10 °C, 25 °C, 40 °C, hotter
  const cv::Mat3b grey = display_image(kelvin, Display16::kCentikelvin);
  EXPECT_EQ(grey(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(grey(0, 1), cv::Vec3b(128, 128, 128));
  EXPECT_EQ(grey(0, 2), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(grey(0, 3), cv::Vec3b(255, 255, 255));
}

TEST(ImageCompare, SixteenBitArtifactsAreViewable) {
  TempDir dir;
  const cv::Mat1w a = thermal();
  cv::Mat1w b = a.clone();
  b += 50;
  const CompareResult r = compare_images(a, b, Tolerance{});
  const Artifacts out =
      write_failure_artifacts(dir / "t", encode_png(a), encode_png(b), r, Display16::kCentikelvin, {}, "t");
  EXPECT_EQ(read_png(out.compare).type(), CV_8UC3);
  EXPECT_EQ(read_png(out.actual).type(), CV_16UC1);  // the data itself, as compared
}

// case.yaml -----------------------------------------------------------------------------------

struct CaseFolder {
  TempDir dir;
  fs::path write(const std::string& yaml) {
    write_text(dir / "c" / "scene.yaml", "version: 1\n");
    write_text(dir / "c" / "case.yaml", yaml);
    return dir / "c";
  }
};

TEST(GoldenCase, ReadsAllKeys) {
  CaseFolder f;
  const GoldenCase c = load_golden_case(f.write(
      "description: d\nscene: scene.yaml\nframes: 3\nframe: 1\nseed: 9\noutput: figure1\npanel_width: 160\n"
      "panel_height: 128\ntolerance: {threshold: 3, max_fraction: 0.001, max_rms: 0.5, reason: llvmpipe}\n"));
  EXPECT_EQ(c.name, "c");
  EXPECT_EQ(c.output, GoldenOutput::kFigure1);
  ASSERT_EQ(c.scenes.size(), 1u);
  EXPECT_EQ(c.scenes[0].filename(), "scene.yaml");
  EXPECT_EQ(c.simulate_frames, 3);
  EXPECT_EQ(c.compared_frames, std::vector<int>{1});
  EXPECT_EQ(c.seed, 9u);
  EXPECT_EQ(c.panel_width_px, 160);
  EXPECT_EQ(c.panel_height_px, 128);
  EXPECT_EQ(c.tolerance.threshold, 3.0);
  EXPECT_EQ(c.tolerance.max_fraction, 0.001);
  EXPECT_EQ(c.tolerance.max_rms, 0.5);
}

TEST(GoldenCase, GridTakesAListOfFrames) {
  CaseFolder f;
  const GoldenCase c = load_golden_case(f.write("scenes: [scene.yaml, scene.yaml]\nframes: [0, 4]\noutput: grid\n"));
  EXPECT_EQ(c.scenes.size(), 2u);
  EXPECT_EQ(c.simulate_frames, 5);
  EXPECT_EQ(c.compared_frames, (std::vector<int>{0, 4}));
}

std::string error_of(CaseFolder& f, const std::string& yaml) {
  try {
    load_golden_case(f.write(yaml));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(GoldenCase, StrictErrorsNameTheFileAndLine) {
  CaseFolder f;
  const std::string file = (f.dir / "c" / "case.yaml").string();
  EXPECT_EQ(error_of(f, "scene: scene.yaml\nframes: 1\noutput: labels\ncolour: red\n"),
            file + ":4: unknown key 'colour' (expected one of: description, scene, scenes, frames, frame, seed, output, "
                   "panel_width, panel_height, tolerance)");
  EXPECT_EQ(error_of(f, "scene: scene.yaml\nframes: 1\noutput: labels\ntolerance: {treshold: 1}\n"),
            file + ":4: unknown key 'tolerance.treshold' (expected one of: threshold, max_fraction, max_rms, reason)");
  EXPECT_EQ(error_of(f, "scene: scene.yaml\nframes: 2\nframe: 2\noutput: labels\n"),
            file + ":3: frame: 2 is not simulated (frames: 2 gives frames 0..1)");
  EXPECT_EQ(error_of(f, "scene: scene.yaml\nframes: 1\noutput: pictures\n"),
            file + ":3: output: unknown output 'pictures' (expected labels, thermal, camera_panel, radar_panel, figure1 or grid)");
  EXPECT_EQ(error_of(f, "scene: nope.yaml\nframes: 1\noutput: labels\n").rfind(file + ":1: scene: no such scene file 'nope.yaml'", 0), 0u);
  EXPECT_EQ(error_of(f, "scene: scene.yaml\nframes: 1\noutput: labels\ntolerance: {max_fraction: 0.1}\n").rfind(file + ":4: tolerance: a threshold or max_fraction above 0 needs a 'reason'", 0), 0u);
  EXPECT_EQ(error_of(f, "scene: scene.yaml\nframes: 1\noutput: labels\npanel_width: 320\n").rfind(file + ":4: panel_width: applies to panel", 0), 0u);
  EXPECT_EQ(error_of(f, "scene: scene.yaml\nframes: [0, 1]\noutput: labels\n"), file + ":2: frames: a list of frames applies to output 'grid' only");
  EXPECT_EQ(error_of(f, "scene: scene.yaml\nframes: x\noutput: labels\n"), file + ":2: frames: expected an integer, got 'x'");
  EXPECT_EQ(error_of(f, "scene: scene.yaml\nframes: 1\noutput: labels\nseed: 1\nseed: 2\n"), file + ":5: duplicate key 'seed'");
  EXPECT_EQ(error_of(f, "scene: [scene.yaml\n").rfind(file + ":", 0), 0u);
  EXPECT_EQ(error_of(f, "frames: 1\noutput: labels\n").rfind(file + ":1: missing required key 'scene'", 0), 0u);
  TempDir empty;
  fs::create_directories(empty / "c");
  try {
    load_golden_case(empty / "c");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (empty / "c" / "case.yaml").string());
  }
}

}  // namespace
}  // namespace radar4d::render
