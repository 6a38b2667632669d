// `radar4d render` as a user runs it: on a fresh `radar4d simulate` output, both layouts give a
// PNG of the expected size; bad input exits with 2 and one error line naming the problem, and
// writes nothing.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "infer/io/image_png.hpp"
#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

class RenderCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const CommandResult sim = run_radar4d("simulate " + quote(fs::path(RADAR4D_SOURCE_DIR) / "scenes" / "yard_demo.yaml") +
                                          " --frames 2 --out " + quote(run()));
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path run() { return dir_->path() / "yard"; }
  static fs::path out(const std::string& name) { return dir_->path() / "renders" / name; }
  static TempDir* dir_;
};
TempDir* RenderCli::dir_ = nullptr;

cv::Mat decode(const fs::path& png) { return cv::imread(png.string(), cv::IMREAD_UNCHANGED); }

void expect_one_error_line(const CommandResult& r, const std::string& fragment) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto lines = split_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("radar4d: error: ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(fragment), std::string::npos) << lines[0];
}

TEST_F(RenderCli, Figure1StripOfAFrame) {
  const CommandResult r = run_radar4d("render " + quote(run()) + " --frames 1 --out " + quote(out("fig1.png")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat strip = decode(out("fig1.png"));
  ASSERT_FALSE(strip.empty());
  EXPECT_EQ(strip.type(), CV_8UC3);
  // Four 640×512 panels with 4-px gaps, a title band above them.
  EXPECT_EQ(strip.cols, 4 * 640 + 5 * 4);
  EXPECT_GT(strip.rows, 512 + 2 * 4);
  EXPECT_LT(strip.rows, 512 + 2 * 4 + 40);
  EXPECT_FALSE(fs::exists(out(".fig1.png.tmp")));

  const CommandResult square = run_radar4d("render " + quote(run()) + " --two-by-two --panel-width 320 --coloring doppler --out " +
                                           quote(out("square.png")));
  ASSERT_EQ(square.exit_code, 0) << square.err;
  const cv::Mat s = decode(out("square.png"));
  EXPECT_EQ(s.cols, 2 * 320 + 3 * 4);
  EXPECT_GT(s.rows, 2 * 256 + 3 * 4);
}

TEST_F(RenderCli, GridOfFramesIsDeterministic) {
  const std::string args = "render " + quote(run()) + " --layout grid --frames 0-1 --panel-width 320 --radar-row --out ";
  ASSERT_EQ(run_radar4d(args + quote(out("grid.png"))).exit_code, 0);
  const cv::Mat grid = decode(out("grid.png"));
  ASSERT_FALSE(grid.empty());
  // Two columns, four rows of 320×256 (camera, thermal, ground truth, radar), plus labels.
  EXPECT_GT(grid.cols, 2 * 320 + 3 * 4);
  EXPECT_LT(grid.cols, 2 * 320 + 3 * 4 + 40);
  EXPECT_GT(grid.rows, 4 * 256 + 5 * 4);
  ASSERT_EQ(run_radar4d(args + quote(out("grid2.png"))).exit_code, 0);
  EXPECT_EQ(read_bytes(out("grid.png")), read_bytes(out("grid2.png")));
  // llvmpipe on one rasterizer thread draws the same bytes.
  const CommandResult one = run_command("LP_NUM_THREADS=1 " + radar4d_command(args + quote(out("grid1.png"))));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(read_bytes(out("grid.png")), read_bytes(out("grid1.png")));
}

TEST_F(RenderCli, BadInputExitsWithTwoAndOneLine) {
  expect_one_error_line(run_radar4d("render " + quote(dir_->path() / "nowhere") + " --out " + quote(out("x.png"))),
                        "no such folder");
  expect_one_error_line(run_radar4d("render " + quote(run()) + " --frames 7 --out " + quote(out("x.png"))),
                        "no frame 7 (it has 0–1)");
  expect_one_error_line(run_radar4d("render " + quote(run()) + " --frames 0,x --out " + quote(out("x.png"))), "--frames");
  expect_one_error_line(run_radar4d("render " + quote(run()) + " --out " + quote(out("x.jpg"))), ".png");
  expect_one_error_line(run_radar4d("render " + quote(run()) + " --layout poster --out " + quote(out("x.png"))), "layout");
  // An output folder that cannot be made: its parent is a file.
  expect_one_error_line(run_radar4d("render " + quote(run()) + " --out " + quote(run() / "scene.yaml" / "x.png")),
                        "cannot create the output folder");
  EXPECT_FALSE(fs::exists(out("x.png")));
  // Nothing was made for the failed runs: not even the output folder.
  const CommandResult r = run_radar4d("render " + quote(run()) + " --frames 9 --out " + quote(dir_->path() / "new" / "x.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir_->path() / "new"));
}

TEST_F(RenderCli, WrongSizedOrCorruptImageNamesTheFile) {
  TempDir copy;
  fs::copy(run(), copy / "yard", fs::copy_options::recursive);
  const fs::path camera = copy / "yard" / "frames" / "000000" / "camera.png";
  infer::write_rgb8_png(camera, Rgb8Image(320, 256));
  expect_one_error_line(run_radar4d("render " + quote(copy / "yard") + " --out " + quote(copy / "x.png")),
                        "camera.png is 320×256 but frame.json says 640×512");
  write_text(copy / "yard" / "frames" / "000000" / "thermal.png", "garbage");
  infer::write_rgb8_png(camera, Rgb8Image(640, 512));
  expect_one_error_line(run_radar4d("render " + quote(copy / "yard") + " --out " + quote(copy / "x.png")), "thermal.png");
  EXPECT_FALSE(fs::exists(copy / "x.png"));
}

}  // namespace
}  // namespace radar4d::testing
