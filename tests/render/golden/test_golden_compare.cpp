// The comparator self-test (rendering-and-golden.md): the committed goldens of tests/golden/,
// perturbed the smallest ways that matter, must each fail under the case's own tolerance;
// unperturbed and re-encoded copies must pass stage 1.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "render/golden/golden_case.hpp"
#include "render/golden/image_compare.hpp"
#include "tests/support/test_support.hpp"

namespace radar4d::render {
namespace {

namespace fs = std::filesystem;

const fs::path kGoldenDir = fs::path(RADAR4D_SOURCE_DIR) / "tests" / "golden";

struct Golden {
  GoldenCase spec;
  std::vector<std::uint8_t> png;
  cv::Mat image;
};

Golden golden(const std::string& name) {
  Golden g;
  g.spec = load_golden_case(kGoldenDir / name);
  if (!fs::exists(g.spec.expected_png)) {
    ADD_FAILURE() << g.spec.expected_png << " is missing: run radar4d golden update tests/golden --case " << name;
    return g;
  }
  g.png = read_file_bytes(g.spec.expected_png);
  g.image = decode_png(g.png, g.spec.expected_png.string());
  return g;
}

std::vector<std::string> all_cases() {
  std::vector<std::string> names;
  for (const fs::path& folder : golden_case_folders(kGoldenDir)) names.push_back(folder.filename().string());
  return names;
}

// The person's pixels (labels > 0) of the labels golden.
cv::Mat person_mask(const cv::Mat& labels) { return labels > 0; }

TEST(GoldenSelfTest, TheSixCasesExist) {
  const auto names = all_cases();
  for (const char* needed : {"labels", "thermal", "camera_panel", "radar_panel", "figure1", "grid"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), needed), names.end()) << needed;
  }
}

TEST(GoldenSelfTest, UnperturbedCopiesPassStageOne) {
  for (const auto& name : all_cases()) {
    const Golden g = golden(name);
    if (g.image.empty()) continue;
    const CompareResult r = compare_images(g.image, decode_png(g.png, "copy"), g.spec.tolerance);
    EXPECT_EQ(r.outcome, CompareResult::Outcome::kIdentical) << name << ": " << r.summary();
  }
}

TEST(GoldenSelfTest, ReencodedCopiesPassStageOne) {
  for (const auto& name : all_cases()) {
    const Golden g = golden(name);
    if (g.image.empty()) continue;
    // Another zlib level than the writer's: the first one that changes the bytes.
    std::vector<std::uint8_t> reencoded;
    for (int level : {0, 9, 1, 3}) {
      ASSERT_TRUE(cv::imencode(".png", g.image, reencoded, {cv::IMWRITE_PNG_COMPRESSION, level}));
      if (reencoded != g.png) break;
    }
    ASSERT_NE(reencoded, g.png) << name << ": the re-encoding should change the bytes";
    const CompareResult r = compare_images(g.image, decode_png(reencoded, "re-encoded"), g.spec.tolerance);
    EXPECT_EQ(r.outcome, CompareResult::Outcome::kIdentical) << name << ": " << r.summary();
  }
}

TEST(GoldenSelfTest, PersonMovedByOnePixelIsCaught) {
  const Golden g = golden("labels");
  ASSERT_FALSE(g.image.empty());
  ASSERT_EQ(g.image.type(), CV_16UC1);
  const int person_pixels = cv::countNonZero(person_mask(g.image));
  ASSERT_GT(person_pixels, 50) << "the labels golden should show the person";
  for (const cv::Point shift : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
    // Only the person's ids move; the background stays where it was.
    cv::Mat1w moved(g.image.size(), static_cast<std::uint16_t>(0));
    for (int v = 0; v < g.image.rows; ++v) {
      for (int u = 0; u < g.image.cols; ++u) {
        const std::uint16_t id = g.image.at<std::uint16_t>(v, u);
        const int tu = u + shift.x, tv = v + shift.y;
        if (id != 0 && tu >= 0 && tv >= 0 && tu < moved.cols && tv < moved.rows) moved(tv, tu) = id;
      }
    }
    const CompareResult r = compare_images(g.image, moved, g.spec.tolerance);
    EXPECT_FALSE(r.passed()) << "shift " << shift << ": " << r.summary();
    EXPECT_GT(r.differing_pixels, 0);
  }
}

TEST(GoldenSelfTest, FourByFourMaskBlockIsCaught) {
  // On the label mask: a 4x4 block at the person's edge flipped between person and background.
  const Golden labels = golden("labels");
  ASSERT_FALSE(labels.image.empty());
  std::vector<cv::Point> person;
  cv::findNonZero(person_mask(labels.image), person);
  ASSERT_FALSE(person.empty());
  const cv::Rect box = cv::boundingRect(person);
  const cv::Rect block(box.x + box.width / 2 - 2, box.y + box.height / 2 - 2, 4, 4);
  cv::Mat1w flipped = labels.image.clone();
  for (int v = block.y; v < block.y + 4; ++v) {
    for (int u = block.x; u < block.x + 4; ++u) flipped(v, u) = flipped(v, u) == 0 ? 1 : 0;
  }
  CompareResult r = compare_images(labels.image, flipped, labels.spec.tolerance);
  EXPECT_FALSE(r.passed()) << r.summary();
  EXPECT_EQ(r.differing_pixels, 16);

  // On the figure1 strip: a 4x4 block of its mask panel (the last panel of the strip) changed.
  const Golden figure = golden("figure1");
  ASSERT_FALSE(figure.image.empty());
  ASSERT_EQ(figure.image.type(), CV_8UC3);
  const int panel_w = figure.spec.panel_width_px, panel_h = figure.spec.panel_height_px;
  ASSERT_GE(figure.image.cols, panel_w);
  ASSERT_GE(figure.image.rows, panel_h);
  for (const cv::Point at : {cv::Point(figure.image.cols - panel_w / 2, figure.image.rows - panel_h / 2),
                             cv::Point(figure.image.cols / 2, figure.image.rows / 2), cv::Point(2, 2)}) {
    cv::Mat3b changed = figure.image.clone();
    for (int v = at.y - 2; v < at.y + 2; ++v) {
      for (int u = at.x - 2; u < at.x + 2; ++u) {
        cv::Vec3b& px = changed(v, u);
        for (int c = 0; c < 3; ++c) px[c] = static_cast<std::uint8_t>(px[c] + 128);  // flip white and black
      }
    }
    r = compare_images(figure.image, changed, figure.spec.tolerance);
    EXPECT_FALSE(r.passed()) << at << ": " << r.summary();
    EXPECT_EQ(r.differing_pixels, 16) << at;
  }
}

TEST(GoldenSelfTest, HalfAKelvinIsCaught) {
  const Golden g = golden("thermal");
  ASSERT_FALSE(g.image.empty());
  ASSERT_EQ(g.image.type(), CV_16UC1);
  // Everywhere.
  cv::Mat1w warmer = g.image.clone();
  warmer += 50;  // 0.5 K at 0.01 K per count
  CompareResult r = compare_images(g.image, warmer, g.spec.tolerance);
  EXPECT_FALSE(r.passed()) << r.summary();
  EXPECT_DOUBLE_EQ(r.max_diff, 50.0);
  // On the person alone (labels.png is in the thermal camera frame, pixel for pixel).
  const Golden labels = golden("labels");
  ASSERT_EQ(labels.image.size(), g.image.size());
  cv::Mat1w warmer_person = g.image.clone();
  cv::add(warmer_person, cv::Scalar(50), warmer_person, person_mask(labels.image));
  r = compare_images(g.image, warmer_person, g.spec.tolerance);
  EXPECT_FALSE(r.passed()) << r.summary();
  EXPECT_EQ(r.differing_pixels, cv::countNonZero(person_mask(labels.image)));
}

TEST(GoldenSelfTest, EveryCaseIsExactOrSaysWhy) {
  for (const auto& name : all_cases()) {
    const GoldenCase c = load_golden_case(kGoldenDir / name);
    const bool loosened = c.tolerance.threshold.value_or(0) > 0 || c.tolerance.max_fraction > 0;
    if (loosened) {
      EXPECT_FALSE(c.tolerance.reason.empty()) << name;
    }
  }
}

}  // namespace
}  // namespace radar4d::render
