// labels.png as a file format: write_label_png writes a 16-bit single-channel PNG that our
// reader and an independent one (tests/infer/read_png16.py, Python standard library) read back
// value for value, ids above 255 included; the write is atomic; read_label_png rejects what is
// not a 16-bit single-channel PNG with an InputError naming the file.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/label_image.hpp"
#include "infer/io/label_png.hpp"
#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

using infer::read_label_png;
using infer::write_label_png;

// Odd sizes (rows are not a multiple of anything), every id class: background, small ids,
// ids above 255 (the high byte matters) and the largest.
LabelImage varied_labels(int width_px = 37, int height_px = 23) {
  LabelImage labels(width_px, height_px);
  for (int v = 0; v < height_px; ++v) {
    for (int u = 0; u < width_px; ++u) {
      const int k = v * width_px + u;
      labels.at(u, v) = static_cast<std::uint16_t>(k % 7 == 0 ? 0 : (k * 2654435761u) >> 16);
    }
  }
  labels.at(0, 0) = 65535;
  labels.at(1, 0) = 256;
  labels.at(2, 0) = 1;
  return labels;
}

// Runs the Python reader; its lines, or a failure naming what it said.
std::vector<std::string> python_read(const fs::path& file, const std::string& flags = "") {
  const fs::path script = fs::path(RADAR4D_SOURCE_DIR) / "tests" / "infer" / "read_png16.py";
  const CommandResult r = run_command(std::string(RADAR4D_PYTHON) + " " + quote(script) + " " + quote(file) + flags);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return split_lines(r.out);
}

void expect_input_error_naming(const fs::path& file, const std::string& detail_part) {
  try {
    (void)read_label_png(file);
    ADD_FAILURE() << file << ": no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(e.detail().find(detail_part), std::string::npos) << e.what();
  }
}

TEST(LabelPng, RoundTripsThroughOurReaderAndAnIndependentOne) {
  TempDir tmp;
  const LabelImage labels = varied_labels();
  const fs::path file = tmp / "labels.png";
  write_label_png(file, labels);
  EXPECT_TRUE(list_tree(tmp.path()) == std::vector<std::string>{"labels.png"}) << "a temporary file was left behind";

  const LabelImage back = read_label_png(file);
  EXPECT_EQ(back.width_px, labels.width_px);
  EXPECT_EQ(back.height_px, labels.height_px);
  EXPECT_TRUE(back.ids == labels.ids);

  const auto lines = python_read(file);
  ASSERT_EQ(lines.size(), static_cast<size_t>(labels.height_px) + 1);
  EXPECT_EQ(lines[0], "37 23 16 0");  // width, height, bit depth 16, colour type 0 (grayscale)
  for (int v = 0; v < labels.height_px; ++v) {
    std::string expected;
    for (int u = 0; u < labels.width_px; ++u) expected += (u ? " " : "") + std::to_string(labels.at(u, v));
    EXPECT_EQ(lines[static_cast<size_t>(v) + 1], expected) << "row " << v;
  }
}

TEST(LabelPng, IdsAboveAByteSurvive) {
  TempDir tmp;
  LabelImage labels(640, 512);
  labels.at(10, 20) = 256;
  labels.at(11, 20) = 257;
  labels.at(639, 511) = 1000;
  labels.at(0, 511) = 65535;
  write_label_png(tmp / "labels.png", labels);
  const LabelImage back = read_label_png(tmp / "labels.png");
  EXPECT_EQ(back.at(10, 20), 256);
  EXPECT_EQ(back.at(11, 20), 257);
  EXPECT_EQ(back.at(639, 511), 1000);
  EXPECT_EQ(back.at(0, 511), 65535);
  EXPECT_TRUE(back.ids == labels.ids);
  const auto histogram = python_read(tmp / "labels.png", " --histogram");
  EXPECT_EQ(histogram, (std::vector<std::string>{"640 512 16 0", "0 327676", "256 1", "257 1", "1000 1", "65535 1"}));
}

TEST(LabelPng, OverwritesAnExistingFile) {
  TempDir tmp;
  write_text(tmp / "labels.png", "old");
  write_label_png(tmp / "labels.png", varied_labels());
  EXPECT_TRUE(read_label_png(tmp / "labels.png").ids == varied_labels().ids);
  EXPECT_TRUE(list_tree(tmp.path()) == std::vector<std::string>{"labels.png"});
}

TEST(LabelPng, AnImageWhoseSizeAndIdsDisagreeIsNotWritten) {
  TempDir tmp;
  LabelImage labels(4, 4);
  labels.ids.pop_back();
  EXPECT_THROW(write_label_png(tmp / "labels.png", labels), std::invalid_argument);
  EXPECT_THROW(write_label_png(tmp / "empty.png", LabelImage{}), std::invalid_argument);
  EXPECT_TRUE(list_tree(tmp.path()).empty());
}

TEST(LabelPng, BadFilesRaiseInputErrorNamingTheFile) {
  TempDir tmp;
  expect_input_error_naming(tmp / "missing.png", "no such file");
  fs::create_directories(tmp / "folder.png");
  expect_input_error_naming(tmp / "folder.png", "not a regular file");

  write_text(tmp / "garbage.png", "this is not an image at all, just some text that is long enough");
  expect_input_error_naming(tmp / "garbage.png", "not a PNG file");
  write_text(tmp / "empty.png", "");
  expect_input_error_naming(tmp / "empty.png", "not a PNG file");

  // Real PNGs of the wrong kind, written by OpenCV itself.
  cv::Mat rgb(8, 9, CV_8UC3, cv::Scalar(10, 200, 30));
  ASSERT_TRUE(cv::imwrite((tmp / "rgb8.png").string(), rgb));
  expect_input_error_naming(tmp / "rgb8.png", "8-bit RGB");
  cv::Mat gray8(8, 9, CV_8UC1, cv::Scalar(3));
  ASSERT_TRUE(cv::imwrite((tmp / "gray8.png").string(), gray8));
  expect_input_error_naming(tmp / "gray8.png", "8-bit grayscale");
  cv::Mat rgb16(8, 9, CV_16UC3, cv::Scalar(1000, 2, 3));
  ASSERT_TRUE(cv::imwrite((tmp / "rgb16.png").string(), rgb16));
  expect_input_error_naming(tmp / "rgb16.png", "16-bit RGB");

  // A JPEG is an image, but not a PNG.
  ASSERT_TRUE(cv::imwrite((tmp / "photo.jpg").string(), gray8));
  fs::rename(tmp / "photo.jpg", tmp / "photo.png");
  expect_input_error_naming(tmp / "photo.png", "not a PNG file");

  // A valid label PNG cut short: the header is fine, the data is not.
  write_label_png(tmp / "whole.png", varied_labels(200, 100));
  const std::string whole = read_bytes(tmp / "whole.png");
  write_text(tmp / "truncated.png", whole.substr(0, 40));
  expect_input_error_naming(tmp / "truncated.png", "truncated PNG");
  write_text(tmp / "cut_in_data.png", whole.substr(0, whole.size() / 2));
  expect_input_error_naming(tmp / "cut_in_data.png", "truncated PNG");
  write_text(tmp / "header_only.png", whole.substr(0, 20));
  expect_input_error_naming(tmp / "header_only.png", "truncated PNG header");
  std::string flipped = whole;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x40);
  write_text(tmp / "flipped.png", flipped);
  expect_input_error_naming(tmp / "flipped.png", "fails its CRC");
  // Reading never changes the input.
  EXPECT_EQ(read_bytes(tmp / "whole.png"), whole);
}

}  // namespace
}  // namespace radar4d::testing
