// The canvas draws exact pixels: discs cover the pixels whose centres lie within the radius,
// with the outline color on the rim; rectangles cover exactly their pixels; images come back
// unchanged; the read-back is top-down; two renders are byte-identical.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "render/gl/canvas.hpp"

namespace radar4d::render {
namespace {

constexpr Rgb8 kBlack{0, 0, 0};
constexpr Rgb8 kFill{200, 40, 10};
constexpr Rgb8 kOutline{10, 220, 30};

Rgb8 at(const cv::Mat3b& image, int u, int v) { return Rgb8::from_bgr(image(v, u)); }

class CanvasTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    context_ = create_offscreen_gl_context(256, 256).release();
    canvas_ = new Canvas(*context_);
  }
  static void TearDownTestSuite() {
    delete canvas_;
    delete context_;
  }
  static GlContext* context_;
  static Canvas* canvas_;
};
GlContext* CanvasTest::context_ = nullptr;
Canvas* CanvasTest::canvas_ = nullptr;

void expect_disc(const cv::Mat3b& image, double cu, double cv_, double r) {
  int covered = 0;
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const double d2 = (u - cu) * (u - cu) + (v - cv_) * (v - cv_);
      const double inner = std::max(r - 1.0, 0.0);
      const Rgb8 expected = d2 > r * r ? kBlack : d2 > inner * inner ? kOutline : kFill;
      ASSERT_EQ(at(image, u, v), expected) << "pixel (" << u << ", " << v << "), distance " << std::sqrt(d2);
      covered += d2 <= r * r;
    }
  }
  EXPECT_GT(covered, 0);
}

TEST_F(CanvasTest, DiscCoversThePixelsWithinItsRadiusWithTheOutlineOnTheRim) {
  for (const auto& [u, v, r] : std::vector<std::tuple<float, float, float>>{
           {20, 30, 5}, {20.3f, 30.6f, 4.5f}, {7, 9, 2}, {40, 12, 6}, {0, 0, 3} /* clipped at the corner */}) {
    canvas_->begin(64, 48);
    const Disc disc{u, v, r, kFill, kOutline};
    canvas_->draw_discs(std::span<const Disc>(&disc, 1));
    expect_disc(canvas_->read_bgr(), u, v, r);
  }
}

TEST_F(CanvasTest, LaterDiscsCoverEarlierOnes) {
  canvas_->begin(32, 32);
  const std::vector<Disc> discs = {{10, 10, 6, {255, 0, 0}, {0, 0, 0}}, {12, 10, 6, {0, 0, 255}, {0, 0, 0}}};
  canvas_->draw_discs(discs);
  const cv::Mat3b image = canvas_->read_bgr();
  EXPECT_EQ(at(image, 12, 10), (Rgb8{0, 0, 255}));
  EXPECT_EQ(at(image, 9, 10), (Rgb8{0, 0, 255}));  // inside both: the later one
  EXPECT_EQ(at(image, 5, 10), (Rgb8{255, 0, 0}));  // only in the first
}

TEST_F(CanvasTest, RectanglesCoverExactlyTheirPixelsAndReadBackIsTopDown) {
  canvas_->begin(40, 30, {1, 2, 3});
  canvas_->fill_rect({5, 2, 7, 3}, kFill);
  canvas_->draw_rect_outline({20, 10, 10, 8}, 2, kOutline);
  const cv::Mat3b image = canvas_->read_bgr();
  for (int v = 0; v < 30; ++v) {
    for (int u = 0; u < 40; ++u) {
      const bool filled = u >= 5 && u < 12 && v >= 2 && v < 5;
      const bool in_box = u >= 20 && u < 30 && v >= 10 && v < 18;
      const bool inner = u >= 22 && u < 28 && v >= 12 && v < 16;
      const Rgb8 expected = filled ? kFill : (in_box && !inner) ? kOutline : Rgb8{1, 2, 3};
      ASSERT_EQ(at(image, u, v), expected) << u << ", " << v;
    }
  }
}

TEST_F(CanvasTest, ImagesComeBackUnchangedAndScaleByIntegerNearest) {
  cv::Mat3b source(17, 23);
  for (int v = 0; v < source.rows; ++v) {
    for (int u = 0; u < source.cols; ++u) {
      source(v, u) = cv::Vec3b(static_cast<std::uint8_t>(u * 11 + v), static_cast<std::uint8_t>(v * 13),
                               static_cast<std::uint8_t>((u * v) % 256));
    }
  }
  canvas_->begin(source.cols, source.rows);
  canvas_->draw_image(source);
  const cv::Mat3b same = canvas_->read_bgr();
  EXPECT_EQ(cv::norm(same, source, cv::NORM_INF), 0.0);

  canvas_->begin(60, 50, {9, 9, 9});
  const cv::Rect target(3, 4, 46, 34);  // 2× the source
  canvas_->draw_image(source, target);
  const cv::Mat3b scaled = canvas_->read_bgr();
  for (int y = 0; y < 50; ++y) {
    for (int x = 0; x < 60; ++x) {
      const cv::Vec3b expected = target.contains({x, y}) ? source((y - target.y) * source.rows / target.height,
                                                                    (x - target.x) * source.cols / target.width)
                                                         : cv::Vec3b(9, 9, 9);
      ASSERT_EQ(scaled(y, x), expected) << x << ", " << y;
    }
  }
}

cv::Mat3b busy_picture(Canvas& canvas) {
  canvas.begin(96, 80, {30, 30, 30});
  cv::Mat3b image(80, 96);
  for (int v = 0; v < 80; ++v) {
    for (int u = 0; u < 96; ++u) image(v, u) = cv::Vec3b(static_cast<std::uint8_t>(u * 2), static_cast<std::uint8_t>(v * 3), 77);
  }
  canvas.draw_image(image);
  std::vector<Disc> discs;
  for (int i = 0; i < 200; ++i) {
    discs.push_back({static_cast<float>((i * 37) % 96) + 0.25f * (i % 4), static_cast<float>((i * 53) % 80) + 0.1f * (i % 7),
                     2.0f + static_cast<float>(i % 5), {static_cast<std::uint8_t>(i), 100, static_cast<std::uint8_t>(255 - i)},
                     {20, 20, 20}});
  }
  canvas.draw_discs(discs);
  canvas.draw_rect_outline({10, 10, 40, 30}, 2, {255, 255, 0});
  return canvas.read_bgr();
}

TEST_F(CanvasTest, TwoRendersAreByteIdentical) {
  const cv::Mat3b a = busy_picture(*canvas_);
  const cv::Mat3b b = busy_picture(*canvas_);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  // A second context and canvas in the same process draw the same bytes.
  const auto other_context = create_offscreen_gl_context(128, 128);
  Canvas other(*other_context);
  const cv::Mat3b c = busy_picture(other);
  EXPECT_EQ(cv::norm(a, c, cv::NORM_INF), 0.0);
  // And the first canvas still works after the other context was current.
  const cv::Mat3b d = busy_picture(*canvas_);
  EXPECT_EQ(cv::norm(a, d, cv::NORM_INF), 0.0);
}

TEST_F(CanvasTest, RejectsSizesBeyondTheContextAndDrawingBeforeBegin) {
  EXPECT_THROW(canvas_->begin(257, 10), std::invalid_argument);
  EXPECT_THROW(canvas_->begin(0, 10), std::invalid_argument);
  Canvas fresh(*context_);
  EXPECT_THROW(fresh.read_bgr(), std::logic_error);
}

}  // namespace
}  // namespace radar4d::render
