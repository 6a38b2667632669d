#include "render/golden/golden_case.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "core/yaml_text.hpp"
#include "core/error.hpp"

namespace radar4d::render {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxFrames = 10000;
constexpr int kMinPanelPx = 16;

// case.yaml as it is read: each key checked off, each error with the file and line.
class CaseReader {
 public:
  explicit CaseReader(fs::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const {
    throw InputError(file_.string(), yaml_line_of(at), what);
  }
  [[noreturn]] void fail(int line, const std::string& what) const { throw InputError(file_.string(), line, what); }

  YAML::Node load() const {
    std::error_code ec;
    if (!fs::exists(file_, ec)) fail(0, "no such file (a golden case folder holds case.yaml and expected.png)");
    if (!fs::is_regular_file(file_, ec)) fail(0, "not a regular file");
    std::ifstream in(file_, std::ios::binary);
    if (!in) fail(0, "cannot open for reading");
    std::ostringstream text;
    text << in.rdbuf();
    try {
      std::vector<YAML::Node> documents = load_yaml_documents(text.str());
      if (documents.size() > 1) fail(yaml_line_of(documents[1]), "case.yaml holds one YAML document");
      if (documents.empty() || !documents.front().IsMap()) {
        fail(documents.empty() ? 0 : yaml_line_of(documents.front()), "expected a mapping of case keys");
      }
      return documents.front();
    } catch (const YAML::Exception& e) {
      fail(e.mark.is_null() ? 0 : e.mark.line + 1, "invalid YAML: " + e.msg);
    }
  }

  // Unknown and duplicate keys of `map` are errors.
  void check_keys(const YAML::Node& map, const std::string& path, std::initializer_list<const char*> known) const {
    std::set<std::string> seen;
    for (const auto& item : map) {
      if (!item.first.IsScalar()) fail(item.first, path + "keys must be plain words");
      const std::string key = item.first.Scalar();
      if (!seen.insert(key).second) fail(item.first, "duplicate key '" + path + key + "'");
      if (std::find_if(known.begin(), known.end(), [&](const char* k) { return key == k; }) == known.end()) {
        std::string expected;
        for (const char* k : known) expected += (expected.empty() ? "" : ", ") + std::string(k);
        fail(item.first, "unknown key '" + path + yaml_printable(key) + "' (expected one of: " + expected + ")");
      }
    }
  }

  static bool quoted(const YAML::Node& node) { return node.Tag() == "!"; }

  long long integer(const YAML::Node& node, const std::string& what, long long low, long long high) const {
    if (!node.IsScalar() || quoted(node)) fail(node, what + ": expected an integer, got " + yaml_describe(node));
    const std::string& text = node.Scalar();
    char* end = nullptr;
    errno = 0;
    const long long value = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
      fail(node, what + ": expected an integer, got " + yaml_describe(node));
    }
    if (value < low || value > high) {
      fail(node, what + ": " + text + " is out of range [" + std::to_string(low) + ", " + std::to_string(high) + "]");
    }
    return value;
  }

  std::uint64_t unsigned_integer(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar() || quoted(node)) fail(node, what + ": expected a non-negative integer, got " + yaml_describe(node));
    const std::string& text = node.Scalar();
    char* end = nullptr;
    errno = 0;
    const unsigned long long value = std::strtoull(text.c_str(), &end, 10);
    if (text.empty() || text[0] == '-' || end != text.c_str() + text.size() || errno == ERANGE) {
      fail(node, what + ": expected a non-negative integer, got " + yaml_describe(node));
    }
    return value;
  }

  double number(const YAML::Node& node, const std::string& what, double low, double high) const {
    if (!node.IsScalar() || quoted(node)) fail(node, what + ": expected a number, got " + yaml_describe(node));
    const std::string& text = node.Scalar();
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value)) {
      fail(node, what + ": expected a finite number, got " + yaml_describe(node));
    }
    if (value < low || value > high) {
      std::ostringstream range;
      range << "[" << low << ", " << high << "]";
      fail(node, what + ": " + text + " is out of range " + range.str());
    }
    return value;
  }

  std::string string(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) fail(node, what + ": expected a string, got " + yaml_describe(node));
    return node.Scalar();
  }

  fs::path scene_file(const YAML::Node& node, const std::string& what) const {
    const std::string written = string(node, what);
    if (written.empty()) fail(node, what + ": empty file name");
    const fs::path resolved = fs::path(written).is_absolute() ? fs::path(written) : file_.parent_path() / written;
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec)) {
      fail(node, what + ": no such scene file '" + yaml_printable(written) + "' (looked for " + resolved.string() + ")");
    }
    return fs::absolute(resolved, ec).lexically_normal();
  }

 private:
  fs::path file_;
};

bool is_panel_output(GoldenOutput output) { return output != GoldenOutput::kLabels && output != GoldenOutput::kThermal; }

}  // namespace

std::string output_name(GoldenOutput output) {
  switch (output) {
    case GoldenOutput::kLabels: return "labels";
    case GoldenOutput::kThermal: return "thermal";
    case GoldenOutput::kCameraPanel: return "camera_panel";
    case GoldenOutput::kRadarPanel: return "radar_panel";
    case GoldenOutput::kFigure1: return "figure1";
    case GoldenOutput::kGrid: return "grid";
  }
  return "?";
}

Display16 display_for(GoldenOutput output) {
  switch (output) {
    case GoldenOutput::kLabels: return Display16::kLabelIds;
    case GoldenOutput::kThermal: return Display16::kCentikelvin;
    default: return Display16::kRaw16;
  }
}

GoldenCase load_golden_case(const fs::path& folder) {
  GoldenCase c;
  c.folder = folder;
  c.name = folder.filename().string();
  if (c.name.empty() || c.name == ".") c.name = fs::absolute(folder).lexically_normal().parent_path().filename().string();
  c.case_file = folder / "case.yaml";
  c.expected_png = folder / "expected.png";
  const CaseReader reader(c.case_file);
  const YAML::Node root = reader.load();
  reader.check_keys(root, "", {"description", "scene", "scenes", "frames", "frame", "seed", "output", "panel_width",
                               "panel_height", "tolerance"});

  if (const YAML::Node d = root["description"]) c.description = reader.string(d, "description");

  // output first: what the other keys may be depends on it.
  const YAML::Node output = root["output"];
  if (!output) reader.fail(root, "missing required key 'output' (labels, thermal, camera_panel, radar_panel, figure1 or grid)");
  const std::string output_text = reader.string(output, "output");
  bool known = false;
  for (GoldenOutput o : {GoldenOutput::kLabels, GoldenOutput::kThermal, GoldenOutput::kCameraPanel,
                         GoldenOutput::kRadarPanel, GoldenOutput::kFigure1, GoldenOutput::kGrid}) {
    if (output_name(o) == output_text) {
      c.output = o;
      known = true;
    }
  }
  if (!known) {
    reader.fail(output, "output: unknown output '" + output_text +
                            "' (expected labels, thermal, camera_panel, radar_panel, figure1 or grid)");
  }
  const bool grid = c.output == GoldenOutput::kGrid;

  const YAML::Node scene = root["scene"];
  const YAML::Node scenes = root["scenes"];
  if (scene && scenes) reader.fail(scenes, "give either 'scene' or 'scenes', not both");
  if (scene) {
    c.scenes.push_back(reader.scene_file(scene, "scene"));
  } else if (scenes) {
    if (!grid) reader.fail(scenes, "scenes: several scenes apply to output 'grid' only (use 'scene')");
    if (!scenes.IsSequence() || scenes.size() == 0) reader.fail(scenes, "scenes: expected a non-empty list of scene files");
    for (size_t i = 0; i < scenes.size(); ++i) {
      c.scenes.push_back(reader.scene_file(scenes[i], "scenes[" + std::to_string(i) + "]"));
    }
  } else {
    reader.fail(root, "missing required key 'scene' (a scene file relative to the case folder)");
  }

  const YAML::Node frames = root["frames"];
  const YAML::Node frame = root["frame"];
  if (!frames) reader.fail(root, "missing required key 'frames' (how many frames to simulate)");
  if (frames.IsSequence()) {
    if (!grid) reader.fail(frames, "frames: a list of frames applies to output 'grid' only");
    if (frame) reader.fail(frame, "frame: not with a list of frames (the list names the frames compared)");
    if (frames.size() == 0) reader.fail(frames, "frames: expected a non-empty list of frame indices");
    for (size_t i = 0; i < frames.size(); ++i) {
      c.compared_frames.push_back(
          static_cast<int>(reader.integer(frames[i], "frames[" + std::to_string(i) + "]", 0, kMaxFrames - 1)));
    }
    c.simulate_frames = *std::max_element(c.compared_frames.begin(), c.compared_frames.end()) + 1;
  } else {
    c.simulate_frames = static_cast<int>(reader.integer(frames, "frames", 1, kMaxFrames));
    const int k = frame ? static_cast<int>(reader.integer(frame, "frame", 0, kMaxFrames - 1)) : c.simulate_frames - 1;
    if (k >= c.simulate_frames) {
      reader.fail(frame, "frame: " + std::to_string(k) + " is not simulated (frames: " +
                             std::to_string(c.simulate_frames) + " gives frames 0.." +
                             std::to_string(c.simulate_frames - 1) + ")");
    }
    c.compared_frames.push_back(k);
  }

  if (const YAML::Node seed = root["seed"]) c.seed = reader.unsigned_integer(seed, "seed");

  for (const char* key : {"panel_width", "panel_height"}) {
    const YAML::Node size = root[key];
    if (!size) continue;
    if (!is_panel_output(c.output)) {
      reader.fail(size, std::string(key) + ": applies to panel and strip outputs only, not '" + output_text + "'");
    }
    const int px = static_cast<int>(reader.integer(size, key, kMinPanelPx, kMaxGoldenPanelPx));
    (std::string(key) == "panel_width" ? c.panel_width_px : c.panel_height_px) = px;
  }

  if (const YAML::Node t = root["tolerance"]) {
    if (!t.IsMap()) reader.fail(t, "tolerance: expected a mapping {threshold, max_fraction, max_rms, reason}");
    reader.check_keys(t, "tolerance.", {"threshold", "max_fraction", "max_rms", "reason"});
    if (const YAML::Node v = t["threshold"]) c.tolerance.threshold = reader.number(v, "tolerance.threshold", 0.0, 65535.0);
    if (const YAML::Node v = t["max_fraction"]) c.tolerance.max_fraction = reader.number(v, "tolerance.max_fraction", 0.0, 1.0);
    if (const YAML::Node v = t["max_rms"]) c.tolerance.max_rms = reader.number(v, "tolerance.max_rms", 0.0, 65535.0);
    if (const YAML::Node v = t["reason"]) c.tolerance.reason = reader.string(v, "tolerance.reason");
    const bool loosened = c.tolerance.threshold.value_or(0.0) > 0.0 || c.tolerance.max_fraction > 0.0;
    if (loosened && c.tolerance.reason.empty()) {
      reader.fail(t, "tolerance: a threshold or max_fraction above 0 needs a 'reason' (goldens are exact unless a case says why not)");
    }
  }
  return c;
}

std::vector<fs::path> golden_case_folders(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(dir.string(), 0, fs::exists(dir, ec) ? "not a folder (expected a folder of golden cases)"
                                                          : "no such folder (expected a folder of golden cases)");
  }
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_directory()) folders.push_back(entry.path());
  }
  if (ec) throw InputError(dir.string(), 0, "cannot list: " + ec.message());
  std::sort(folders.begin(), folders.end());
  if (folders.empty()) throw InputError(dir.string(), 0, "holds no golden case (a case is a folder with case.yaml)");
  return folders;
}

}  // namespace radar4d::render
