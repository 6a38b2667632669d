// radar4d golden check|update [CASES_DIR]: golden-image regression tests
// (rendering-and-golden.md). Each case folder holds case.yaml (render/golden/golden_case.hpp)
// and expected.png; a case is simulated into a temporary folder with the determinism pins,
// its output produced (labels.png or thermal.png as written, or a panel or strip rendered),
// and compared in two stages (render/golden/image_compare.hpp).
#include <opencv2/core/version.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "app/commands.hpp"
#include "app/simulation_output.hpp"
#include "core/frame_naming.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "render/frame_folder.hpp"
#include "render/golden/golden_case.hpp"
#include "render/golden/image_compare.hpp"
#include "render/layouts.hpp"
#include "render/panels.hpp"
#include "sim/geometry/mesh_loader.hpp"
#include "sim/geometry/ray_caster.hpp"
#include "sim/scene/scene_loader.hpp"

namespace radar4d::app {
namespace {

namespace fs = std::filesystem;
using render::CompareResult;
using render::GoldenCase;
using render::GoldenOutput;

// The determinism pins of every golden run. Counter-based randomness makes the outputs
// independent of the thread count; it is fixed anyway so a regression in that shows up as
// one, not as a flaky golden.
constexpr const char* kEmbreeIsa = "avx2";
constexpr int kGoldenThreads = 2;
constexpr const char* kLlvmpipeVectorWidth = "256";
// The GL context's size: the largest panel a case may ask for (golden_case.hpp).
constexpr int kMaxPanelPx = render::kMaxGoldenPanelPx;

struct GoldenOptions {
  std::string mode;
  std::string cases_dir = "tests/golden";
  std::string case_name;
  std::string artifacts = "out/golden";
};

bool ci_environment() {
  const char* ci = std::getenv("CI");
  if (ci == nullptr) return false;
  std::string value(ci);
  std::transform(value.begin(), value.end(), value.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return value == "true" || value == "1" || value == "yes";
}

// A folder under the system temp dir, removed with the object.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "radar4d-golden-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("cannot create a temporary folder in " + fs::temp_directory_path().string());
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// The GL context is made once, after the pins are set, and serves every case.
class Renderers {
 public:
  render::PanelRenderer& renderer() {
    if (!renderer_) renderer_ = std::make_unique<render::PanelRenderer>(render::PanelOptions{}, kMaxPanelPx);
    return *renderer_;
  }
  std::string gl_description() {
    try {
      return renderer().gl_description();
    } catch (const std::exception& e) {
      return std::string("unavailable (") + e.what() + ")";
    }
  }

 private:
  std::unique_ptr<render::PanelRenderer> renderer_;
};

render::PanelOptions panel_options(const GoldenCase& c) {
  render::PanelOptions options;
  options.width_px = c.panel_width_px;
  options.height_px = c.panel_height_px;
  return options;
}

render::Fingerprint make_fingerprint(Renderers& renderers) {
  sim::RayCasterOptions caster;
  caster.threads = kGoldenThreads;
  caster.isa = kEmbreeIsa;
  return {
      {"gl", renderers.gl_description()},
      {"embree", sim::RayCaster(caster).description()},
      {"opencv", std::string("OpenCV ") + CV_VERSION},
      {"assimp", sim::MeshLoader::library_version()},
      {"libtorch", "not linked"},
  };
}

// Simulates every scene of the case into scratch/<case>/<i>; returns the output folders.
std::vector<fs::path> simulate_case(const GoldenCase& c, const fs::path& scratch) {
  std::vector<fs::path> outputs;
  for (size_t i = 0; i < c.scenes.size(); ++i) {
    SimulationRequest request;
    request.scene = c.scenes[i].string();
    request.out = scratch / c.name / std::to_string(i);
    request.frames = c.simulate_frames;
    request.seed = c.seed;
    request.threads = kGoldenThreads;
    request.embree_isa = kEmbreeIsa;
    request.progress = false;
    const int status = write_simulation(request);
    if (status != 0) {
      throw std::runtime_error("simulating " + c.scenes[i].string() + " for golden case " + c.name + " failed (exit code " +
                               std::to_string(status) + ")");
    }
    outputs.push_back(request.out);
  }
  return outputs;
}

// The case's image as PNG bytes: data outputs as the simulator wrote them, panels rendered.
std::vector<std::uint8_t> produce_output(const GoldenCase& c, const std::vector<fs::path>& simulated,
                                         Renderers& renderers) {
  const int frame = c.compared_frames.front();
  switch (c.output) {
    case GoldenOutput::kLabels:
      return render::read_file_bytes(simulated.front() / "frames" / frame_folder_name(frame) / "labels.png");
    case GoldenOutput::kThermal:
      return render::read_file_bytes(simulated.front() / "frames" / frame_folder_name(frame) / "thermal.png");
    case GoldenOutput::kCameraPanel:
      return render::encode_png(renderers.renderer().camera_panel(render::read_frame(simulated.front(), frame), panel_options(c)));
    case GoldenOutput::kRadarPanel:
      return render::encode_png(renderers.renderer().radar_panel(render::read_frame(simulated.front(), frame), panel_options(c)));
    case GoldenOutput::kFigure1: {
      render::LayoutOptions layout;
      layout.panel = panel_options(c);
      return render::encode_png(render::figure1_strip(renderers.renderer(), render::read_frame(simulated.front(), frame), layout));
    }
    case GoldenOutput::kGrid: {
      std::vector<render::FrameData> columns;
      for (const fs::path& folder : simulated) {
        for (int k : c.compared_frames) columns.push_back(render::read_frame(folder, k));
      }
      render::LayoutOptions layout;
      layout.panel = panel_options(c);
      return render::encode_png(render::grid_strip(renderers.renderer(), columns, layout));
    }
  }
  throw std::logic_error("unknown golden output");
}

std::string fingerprint_line(const render::Fingerprint& fp) {
  std::string line;
  for (const char* key : {"gl", "embree", "opencv", "assimp", "libtorch"}) {
    const auto it = fp.find(key);
    if (it == fp.end()) continue;
    if (!line.empty()) line += "; ";
    line += std::string(key) + ": " + it->second;
  }
  return line;
}

void remove_stale_images(const fs::path& folder) {
  std::error_code ec;
  for (const char* name : {"actual.png", "expected.png", "diff.png", "compare.png"}) fs::remove(folder / name, ec);
}

int run_golden(const GoldenOptions& options) {
  const bool update = options.mode == "update";
  if (update && ci_environment()) {
    throw UsageError("golden update refuses to run with CI=true: expected images are regenerated on a developer "
                     "machine, looked at and committed, never rewritten by CI (use 'radar4d golden check')");
  }
  // Pinned before any GL context exists (llvmpipe reads it when the context is made).
  setenv("LP_NATIVE_VECTOR_WIDTH", kLlvmpipeVectorWidth, 1);

  // Every case is read and checked before anything runs.
  const fs::path dir(options.cases_dir);
  std::vector<fs::path> folders;
  if (options.case_name.empty()) {
    folders = render::golden_case_folders(dir);
  } else {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      throw InputError(dir.string(), 0, "no such folder (expected a folder of golden cases)");
    }
    const fs::path folder = dir / options.case_name;
    if (!fs::is_directory(folder, ec)) {
      std::vector<std::string> names;
      for (const auto& entry : fs::directory_iterator(dir, ec)) {
        if (entry.is_directory()) names.push_back(entry.path().filename().string());
      }
      std::sort(names.begin(), names.end());
      std::string known;
      for (const auto& name : names) known += (known.empty() ? "" : ", ") + name;
      throw InputError(folder.string(), 0, "no such golden case (cases in " + dir.string() + ": " + (known.empty() ? "none" : known) + ")");
    }
    folders.push_back(folder);
  }
  std::vector<GoldenCase> cases;
  std::vector<std::vector<std::uint8_t>> expected(folders.size());
  for (size_t i = 0; i < folders.size(); ++i) {
    cases.push_back(render::load_golden_case(folders[i]));
    for (const fs::path& scene : cases.back().scenes) sim::load_scene(scene.string());
    std::error_code ec;
    const fs::path& png = cases.back().expected_png;
    if (!fs::exists(png, ec)) {
      if (update) continue;
      throw InputError(png.string(), 0, "no expected image yet (run radar4d golden update " + dir.string() + " --case " +
                                            cases.back().name + " to create it, look at it, and commit it)");
    }
    try {
      expected[i] = render::read_file_bytes(png);
      render::decode_png(expected[i], png.string());
    } catch (const std::runtime_error& e) {
      if (!update) throw InputError(png.string(), 0, std::string(e.what()).substr(png.string().size() + 2));
      expected[i].clear();  // update replaces a broken expected image
    }
  }

  Renderers renderers;
  const render::Fingerprint fingerprint = make_fingerprint(renderers);
  std::printf("golden: %s %zu case%s in %s\n", update ? "update" : "check", cases.size(), cases.size() == 1 ? "" : "s",
              dir.string().c_str());
  std::printf("golden: fingerprint: %s\n", fingerprint_line(fingerprint).c_str());
  std::fflush(stdout);

  ScratchDir scratch;
  int failed = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    const GoldenCase& c = cases[i];
    const std::vector<fs::path> simulated = simulate_case(c, scratch.path());
    const std::vector<std::uint8_t> actual = produce_output(c, simulated, renderers);
    const cv::Mat actual_image = render::decode_png(actual, c.name + " output");
    const std::string output = render::output_name(c.output);
    const std::string label = c.name == output ? c.name : c.name + " (" + output + ")";

    if (update) {
      std::string what = "created";
      if (!expected[i].empty()) {
        const CompareResult before =
            render::compare_images(render::decode_png(expected[i], c.expected_png.string()), actual_image, c.tolerance);
        if (before.outcome == CompareResult::Outcome::kIdentical) {
          std::printf("golden: UNCHANGED %s: %s, %s kept\n", label.c_str(), before.summary().c_str(), c.expected_png.string().c_str());
          std::fflush(stdout);
          continue;
        }
        what = "updated (was: " + before.summary() + ")";
      }
      write_file_atomically(c.expected_png, std::string_view(reinterpret_cast<const char*>(actual.data()), actual.size()));
      std::printf("golden: UPDATED %s: %s %dx%d, %s\n", label.c_str(), c.expected_png.string().c_str(), actual_image.cols,
                  actual_image.rows, what.c_str());
      std::fflush(stdout);
      continue;
    }

    const cv::Mat expected_image = render::decode_png(expected[i], c.expected_png.string());
    const CompareResult result = render::compare_images(expected_image, actual_image, c.tolerance);
    const fs::path artifacts = fs::path(options.artifacts) / c.name;
    if (result.passed()) {
      std::error_code ec;
      fs::create_directories(artifacts, ec);
      if (ec) throw UsageError("cannot create artifacts folder " + artifacts.string() + ": " + ec.message());
      remove_stale_images(artifacts);
      write_file_atomically(artifacts / "metrics.json", render::metrics_json(result, fingerprint, c.name));
      std::printf("golden: PASS %s: %s (stage %d); metrics %s\n", label.c_str(), result.summary().c_str(),
                  result.outcome == CompareResult::Outcome::kIdentical ? 1 : 2, (artifacts / "metrics.json").string().c_str());
    } else {
      ++failed;
      const render::Artifacts written = render::write_failure_artifacts(artifacts, expected[i], actual, result,
                                                                        render::display_for(c.output), fingerprint, c.name);
      std::printf("golden: FAIL %s: %s; see %s (actual.png, expected.png, diff.png, metrics.json in %s)\n", label.c_str(),
                  result.summary().c_str(), written.compare.string().c_str(), written.folder.string().c_str());
    }
    std::fflush(stdout);
  }
  if (update) {
    std::printf("golden: done; look at every updated expected.png before committing it\n");
    return 0;
  }
  std::printf("golden: %zu passed, %d failed\n", cases.size() - static_cast<size_t>(failed), failed);
  return failed == 0 ? 0 : 1;
}

}  // namespace

Command add_golden_command(CLI::App& app) {
  auto options = std::make_shared<GoldenOptions>();
  CLI::App* cmd = app.add_subcommand("golden", "Golden-image regression tests: check renders against expected.png, or update them");
  cmd->add_option("mode", options->mode, "check: compare every case; update: rewrite expected.png (refused when CI=true)")
      ->required()
      ->check(CLI::IsMember({"check", "update"}));
  cmd->add_option("cases", options->cases_dir, "Folder of golden cases (each a folder with case.yaml and expected.png)")
      ->capture_default_str();
  cmd->add_option("--case", options->case_name, "Run only this case (its folder name)");
  cmd->add_option("--artifacts", options->artifacts, "Where metrics.json and, on failure, actual/expected/diff/compare.png go")
      ->capture_default_str();
  return [options]() { return run_golden(*options); };
}

}  // namespace radar4d::app
