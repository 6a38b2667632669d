// camera.png and thermal.png as file formats (infer/io/image_png.hpp): an 8-bit RGB image and
// a temperature image round-trip through our writer and reader (temperatures to 0.01 K, as
// round(kelvin × 100) counts, clamped at the ends), OpenCV itself sees the channels in the right
// order and the counts as written, the writes are atomic, and the readers reject what is not
// the format with an InputError naming the file.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/image.hpp"
#include "infer/io/image_png.hpp"
#include "infer/io/label_png.hpp"
#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

using infer::read_rgb8_png;
using infer::read_temperature_png;
using infer::write_rgb8_png;
using infer::write_temperature_png;

// Odd sizes, every byte value somewhere.
Rgb8Image varied_rgb(int width_px = 37, int height_px = 23) {
  Rgb8Image image(width_px, height_px);
  for (size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = static_cast<std::uint8_t>((i * 2654435761u) >> 13);
  image.set(0, 0, {255, 0, 0});
  image.set(1, 0, {0, 255, 0});
  image.set(2, 0, {0, 0, 255});
  return image;
}

// Temperatures from a cold sky to a hot engine, off the 0.01 K grid.
TemperatureImage varied_temperatures(int width_px = 41, int height_px = 19) {
  TemperatureImage image(width_px, height_px);
  for (int v = 0; v < height_px; ++v) {
    for (int u = 0; u < width_px; ++u) image.at(u, v) = static_cast<float>(240.0 + 0.1234567 * (v * width_px + u));
  }
  image.at(0, 0) = 288.15f;
  image.at(1, 0) = 307.155f;
  return image;
}

template <class Read>
void expect_input_error_naming(Read read, const fs::path& file, const std::string& detail_part) {
  try {
    (void)read(file);
    ADD_FAILURE() << file << ": no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(e.detail().find(detail_part), std::string::npos) << e.what();
  }
}

TEST(Rgb8Png, RoundTripsExactlyAndOpenCvSeesTheChannelsInOrder) {
  TempDir tmp;
  const Rgb8Image image = varied_rgb();
  const fs::path file = tmp / "camera.png";
  write_rgb8_png(file, image);
  EXPECT_TRUE(list_tree(tmp.path()) == std::vector<std::string>{"camera.png"}) << "a temporary file was left behind";
  const Rgb8Image back = read_rgb8_png(file);
  EXPECT_EQ(back.width_px, 37);
  EXPECT_EQ(back.height_px, 23);
  EXPECT_TRUE(back.rgb == image.rgb);
  // OpenCV reads colour as B, G, R: the first pixel is pure red.
  const cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(bgr.type(), CV_8UC3);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 255, 0));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 2), cv::Vec3b(255, 0, 0));
  // Overwrites an existing file.
  write_rgb8_png(file, varied_rgb(5, 4));
  EXPECT_EQ(read_rgb8_png(file).width_px, 5);
}

TEST(TemperaturePng, RoundTripsToAHundredthOfAKelvinAsCountsOfKelvinTimesAHundred) {
  TempDir tmp;
  const TemperatureImage image = varied_temperatures();
  const fs::path file = tmp / "thermal.png";
  write_temperature_png(file, image);
  EXPECT_TRUE(list_tree(tmp.path()) == std::vector<std::string>{"thermal.png"});
  const TemperatureImage back = read_temperature_png(file);
  ASSERT_EQ(back.width_px, image.width_px);
  ASSERT_EQ(back.height_px, image.height_px);
  double worst = 0.0;
  for (size_t i = 0; i < image.kelvin.size(); ++i) worst = std::max(worst, std::abs(double(back.kelvin[i]) - image.kelvin[i]));
  std::printf("thermal.png round trip: worst error %.5f K\n", worst);
  EXPECT_LE(worst, 0.005 + 1e-4);
  // The counts as any 16-bit reader sees them.
  const cv::Mat counts = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(counts.type(), CV_16UC1);
  EXPECT_EQ(counts.at<std::uint16_t>(0, 0), 28815);
  EXPECT_EQ(counts.at<std::uint16_t>(0, 1), static_cast<std::uint16_t>(std::lround(307.155f * 100.0)));
  EXPECT_EQ(counts.at<std::uint16_t>(0, 2), static_cast<std::uint16_t>(std::lround(image.at(2, 0) * 100.0)));
  // Written again from what was read: the same counts (the format is a fixed point).
  write_temperature_png(tmp / "again.png", back);
  EXPECT_EQ(read_bytes(tmp / "again.png"), read_bytes(file));
}

TEST(TemperaturePng, OutOfRangeTemperaturesClampAndBadImagesAreNotWritten) {
  TempDir tmp;
  TemperatureImage image(3, 1);
  image.kelvin = {-5.0f, 700.0f, 655.35f};
  write_temperature_png(tmp / "clamped.png", image);
  const TemperatureImage back = read_temperature_png(tmp / "clamped.png");
  EXPECT_EQ(back.kelvin[0], 0.0f);
  EXPECT_NEAR(back.kelvin[1], 655.35f, 1e-4);
  EXPECT_NEAR(back.kelvin[2], 655.35f, 1e-4);

  TemperatureImage not_finite(2, 1);
  not_finite.kelvin[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(write_temperature_png(tmp / "nan.png", not_finite), std::invalid_argument);
  TemperatureImage short_one(4, 4);
  short_one.kelvin.pop_back();
  EXPECT_THROW(write_temperature_png(tmp / "short.png", short_one), std::invalid_argument);
  EXPECT_THROW(write_temperature_png(tmp / "empty.png", TemperatureImage{}), std::invalid_argument);
  Rgb8Image short_rgb(4, 4);
  short_rgb.rgb.pop_back();
  EXPECT_THROW(write_rgb8_png(tmp / "short_rgb.png", short_rgb), std::invalid_argument);
  EXPECT_THROW(write_rgb8_png(tmp / "empty_rgb.png", Rgb8Image{}), std::invalid_argument);
  EXPECT_TRUE(list_tree(tmp.path()) == std::vector<std::string>{"clamped.png"});
}

TEST(ImagePng, BadFilesRaiseInputErrorNamingTheFile) {
  TempDir tmp;
  const auto rgb = [](const fs::path& f) { return read_rgb8_png(f); };
  const auto temperature = [](const fs::path& f) { return read_temperature_png(f); };

  expect_input_error_naming(rgb, tmp / "missing.png", "no such file (expected an 8-bit RGB PNG color image)");
  expect_input_error_naming(temperature, tmp / "missing.png",
                            "no such file (expected a 16-bit single-channel PNG temperature image)");
  fs::create_directories(tmp / "folder.png");
  expect_input_error_naming(rgb, tmp / "folder.png", "not a regular file");
  write_text(tmp / "garbage.png", "this is not an image at all, just some text that is long enough");
  expect_input_error_naming(rgb, tmp / "garbage.png", "not a PNG file");
  expect_input_error_naming(temperature, tmp / "garbage.png", "not a PNG file");

  // Real PNGs of the wrong kind, written by OpenCV itself.
  ASSERT_TRUE(cv::imwrite((tmp / "gray16.png").string(), cv::Mat(8, 9, CV_16UC1, cv::Scalar(1000))));
  expect_input_error_naming(rgb, tmp / "gray16.png", "PNG is 16-bit grayscale, expected an 8-bit RGB (3-channel) color image");
  ASSERT_TRUE(cv::imwrite((tmp / "rgba8.png").string(), cv::Mat(8, 9, CV_8UC4, cv::Scalar(1, 2, 3, 4))));
  expect_input_error_naming(rgb, tmp / "rgba8.png", "8-bit RGBA");
  ASSERT_TRUE(cv::imwrite((tmp / "gray8.png").string(), cv::Mat(8, 9, CV_8UC1, cv::Scalar(3))));
  expect_input_error_naming(rgb, tmp / "gray8.png", "8-bit grayscale");
  expect_input_error_naming(temperature, tmp / "gray8.png", "8-bit grayscale");
  ASSERT_TRUE(cv::imwrite((tmp / "rgb16.png").string(), cv::Mat(8, 9, CV_16UC3, cv::Scalar(1, 2, 3))));
  expect_input_error_naming(rgb, tmp / "rgb16.png", "16-bit RGB");
  ASSERT_TRUE(cv::imwrite((tmp / "rgb8.png").string(), cv::Mat(8, 9, CV_8UC3, cv::Scalar(1, 2, 3))));
  expect_input_error_naming(temperature, tmp / "rgb8.png",
                            "PNG is 8-bit RGB (3 channels), expected a 16-bit single-channel (grayscale) temperature image");

  // Valid files cut short or damaged.
  write_rgb8_png(tmp / "whole.png", varied_rgb(200, 100));
  const std::string whole = read_bytes(tmp / "whole.png");
  write_text(tmp / "cut.png", whole.substr(0, whole.size() / 2));
  expect_input_error_naming(rgb, tmp / "cut.png", "truncated PNG");
  write_text(tmp / "header_only.png", whole.substr(0, 20));
  expect_input_error_naming(rgb, tmp / "header_only.png", "truncated PNG header");
  std::string flipped = whole;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x40);
  write_text(tmp / "flipped.png", flipped);
  expect_input_error_naming(rgb, tmp / "flipped.png", "fails its CRC");
  write_temperature_png(tmp / "thermal.png", varied_temperatures(120, 90));
  const std::string thermal = read_bytes(tmp / "thermal.png");
  write_text(tmp / "thermal_cut.png", thermal.substr(0, thermal.size() - 30));
  expect_input_error_naming(temperature, tmp / "thermal_cut.png", "truncated PNG");
  EXPECT_EQ(read_bytes(tmp / "whole.png"), whole) << "reading changed the input";

  // A label image is 16-bit single-channel too: the label reader's messages still name labels.
  expect_input_error_naming([](const fs::path& f) { return infer::read_label_png(f); }, tmp / "whole.png",
                            "expected a 16-bit single-channel (grayscale) label image");
}

}  // namespace
}  // namespace radar4d::testing
