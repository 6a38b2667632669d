// radar4d render INPUT... --out PNG [--layout figure1|grid] [--frames LIST] ...: figure strips
// (rendering-and-golden.md) from `radar4d simulate` / `run` output folders. Every input frame is
// read and checked before anything is rendered; the PNG is written to a temporary name and
// renamed into place.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <system_error>
#include <vector>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "render/frame_folder.hpp"
#include "render/layouts.hpp"
#include "render/panels.hpp"

namespace radar4d::app {
namespace {

namespace fs = std::filesystem;

struct RenderOptions {
  std::vector<std::string> inputs;
  std::string out;
  std::string layout = "figure1";
  std::string frames;
  std::string coloring = "power";
  int panel_width = 0;
  int panel_height = 0;
  std::string thermal = "white-hot";
  std::string mask = "binary";
  bool two_by_two = false;
  bool no_boxes = false;
  bool no_captions = false;
  bool radar_row = false;
  bool ground_truth_row = false;
  double power_min_db = render::kPowerMinDb;
  double power_max_db = render::kPowerMaxDb;
  double doppler_max_mps = render::kDopplerMaxMps;
};

// "0,5,10", "0-3", "0-3,7": sorted as given, each frame once.
std::vector<int> parse_frame_list(const std::string& list) {
  auto bad = [&]() { return UsageError("--frames: expected a list like 0,5,10 or 0-3, not '" + list + "'"); };
  auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); })) {
      throw bad();
    }
    return std::stoi(s);
  };
  std::vector<int> frames;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    std::string item = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    item.erase(std::remove_if(item.begin(), item.end(), [](unsigned char c) { return std::isspace(c); }), item.end());
    const std::size_t dash = item.find('-');
    if (dash == std::string::npos) {
      frames.push_back(number(item));
    } else {
      const int first = number(item.substr(0, dash)), last = number(item.substr(dash + 1));
      if (last < first || last - first > 100000) throw bad();
      for (int f = first; f <= last; ++f) frames.push_back(f);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::vector<int> unique;
  for (int f : frames) {
    if (std::find(unique.begin(), unique.end(), f) == unique.end()) unique.push_back(f);
  }
  return unique;
}

// Checks the output's name before anything is read (no side effects).
fs::path check_output_name(const std::string& out) {
  const fs::path target(out);
  std::string extension = target.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  if (extension != ".png") throw UsageError("--out: expected a .png file, not '" + out + "'");
  std::error_code ec;
  if (fs::is_directory(target, ec)) throw InputError(out, 0, "is a folder, expected a .png file name");
  return target;
}

int run_render(const RenderOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path out = check_output_name(options.out);
  // The frames --frames lists (never none when it is given), else each input's first frame.
  const std::vector<int> listed = options.frames.empty() ? std::vector<int>{} : parse_frame_list(options.frames);

  // Every frame is read and checked before the GL context is made.
  std::vector<render::FrameData> data;
  for (const std::string& input : options.inputs) {
    if (!listed.empty()) {
      for (int f : listed) data.push_back(render::read_frame(input, f));
    } else {
      const std::vector<int> available = render::frames_in(input);
      if (available.empty()) throw InputError(input, 0, "has no frames (expected frames/<000000>/)");
      data.push_back(render::read_frame(input, available.front()));
    }
  }
  const auto read_done = std::chrono::steady_clock::now();

  render::PanelOptions panel;
  panel.width_px = options.panel_width;
  panel.height_px = options.panel_height;
  panel.coloring = options.coloring == "doppler" ? render::RadarColoring::kDoppler : render::RadarColoring::kPower;
  panel.thermal_style = options.thermal == "inferno" ? render::ThermalStyle::kInferno : render::ThermalStyle::kWhiteHot;
  panel.mask_style = options.mask == "overlay" ? render::MaskStyle::kOverlay : render::MaskStyle::kBinary;
  panel.boxes = !options.no_boxes;
  panel.power_min_db = options.power_min_db;
  panel.power_max_db = options.power_max_db;
  panel.doppler_max_mps = options.doppler_max_mps;
  if (!(panel.power_max_db > panel.power_min_db)) throw UsageError("--power-max-db must be above --power-min-db");
  const cv::Size size = render::panel_size(data.front(), panel);
  if (size.width > 2048 || size.height > 2048) {
    throw UsageError("panels are at most 2048 pixels on a side, not " + std::to_string(size.width) + "x" +
                     std::to_string(size.height));
  }

  render::LayoutOptions layout;
  layout.panel = panel;
  layout.arrangement = options.two_by_two ? render::Figure1Arrangement::kTwoByTwo : render::Figure1Arrangement::kRow;
  layout.captions = !options.no_captions;
  layout.radar_row = options.radar_row;
  layout.ground_truth_row = options.ground_truth_row;

  render::PanelRenderer renderer(panel);
  spdlog::debug("OpenGL: {}", renderer.gl_description());
  cv::Mat3b strip;
  if (options.layout == "grid") {
    strip = render::grid_strip(renderer, data, layout);
  } else {
    // One figure1 strip per frame, stacked.
    std::vector<cv::Mat3b> strips;
    for (const render::FrameData& frame : data) strips.push_back(render::figure1_strip(renderer, frame, layout));
    if (strips.size() == 1) {
      strip = strips.front();
    } else {
      cv::vconcat(strips, strip);
    }
  }
  const auto render_done = std::chrono::steady_clock::now();

  render::write_strip_png(out, strip);
  using ms = std::chrono::duration<double, std::milli>;
  spdlog::info("wrote {} ({}x{}, {} {}, {} frame(s)): read {:.0f} ms, render {:.0f} ms", out.string(), strip.cols,
               strip.rows, options.layout, options.layout == "grid" ? "grid" : "strip", data.size(),
               ms(read_done - start).count(), ms(render_done - read_done).count());
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render figure strips (camera, thermal, radar, masks) from simulate outputs");
  cmd->add_option("input", options->inputs, "Output folders of radar4d simulate or run (grid: one column group each)")
      ->required();
  cmd->add_option("--out", options->out, "The PNG to write")->required();
  cmd->add_option("--layout", options->layout, "figure1: camera | thermal | radar | prediction; grid: the paper's Fig. 5")
      ->check(CLI::IsMember({"figure1", "grid"}))
      ->capture_default_str();
  cmd->add_option("--frames", options->frames,
                  "Frames, like 0,5,10 or 0-3 (default: each input's first frame); figure1 stacks one strip per frame");
  cmd->add_option("--coloring", options->coloring, "Radar discs colored by power (viridis) or doppler (diverging)")
      ->check(CLI::IsMember({"power", "doppler"}))
      ->capture_default_str();
  cmd->add_option("--panel-width", options->panel_width, "Panel width in pixels (default: the camera's)")
      ->check(CLI::Range(16, 2048));
  cmd->add_option("--panel-height", options->panel_height, "Panel height in pixels (default: keeps the camera's aspect)")
      ->check(CLI::Range(16, 2048));
  cmd->add_option("--thermal", options->thermal, "Thermal display: white-hot or inferno (fixed span 10-40 C)")
      ->check(CLI::IsMember({"white-hot", "inferno"}))
      ->capture_default_str();
  cmd->add_option("--mask", options->mask, "Masks as binary (white on black) or overlay (on the camera image)")
      ->check(CLI::IsMember({"binary", "overlay"}))
      ->capture_default_str();
  cmd->add_option("--power-min-db", options->power_min_db, "Power at the bottom of the color scale")->capture_default_str();
  cmd->add_option("--power-max-db", options->power_max_db, "Power at the top of the color scale")->capture_default_str();
  cmd->add_option("--doppler-max-mps", options->doppler_max_mps, "Doppler color scale bound (+/-)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--two-by-two", options->two_by_two, "figure1: panels in a 2x2 square instead of a row");
  cmd->add_flag("--radar-row", options->radar_row, "grid: add a radar row");
  cmd->add_flag("--ground-truth-row", options->ground_truth_row, "grid: add a ground-truth row below the predictions");
  cmd->add_flag("--no-boxes", options->no_boxes, "Do not box the people");
  cmd->add_flag("--no-captions", options->no_captions, "No titles, captions or row labels");
  return [options]() { return run_render(*options); };
}

}  // namespace radar4d::app
