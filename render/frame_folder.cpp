#include "render/frame_folder.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "core/frame_naming.hpp"
#include "core/error.hpp"
#include "infer/io/image_png.hpp"
#include "infer/io/label_png.hpp"
#include "infer/io/png_codec.hpp"
#include "infer/io/radar_pcd.hpp"

namespace radar4d::render {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string size_text(int w, int h) { return std::to_string(w) + "×" + std::to_string(h); }

// frame.json, parsed, with the file's name for the messages.
class JsonFile {
 public:
  explicit JsonFile(fs::path file) : file_(std::move(file)) {
    std::ifstream in(file_, std::ios::binary);
    if (!in) throw InputError(file_.string(), 0, "missing or unreadable");
    std::ostringstream s;
    s << in.rdbuf();
    const std::string text = s.str();
    try {
      root_ = json::parse(text);
    } catch (const json::parse_error& e) {
      // The byte offset into a line number.
      const auto end = std::min<std::size_t>(e.byte, text.size());
      const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
      throw InputError(file_.string(), line, "not valid JSON");
    }
    if (!root_.is_object()) throw InputError(file_.string(), 0, "expected a JSON object");
  }
  // Already parsed (a frame made in memory); `name` stands for the file in messages.
  JsonFile(json root, fs::path name) : file_(std::move(name)), root_(std::move(root)) {
    if (!root_.is_object()) throw InputError(file_.string(), 0, "expected a JSON object");
  }

  const json& root() const { return root_; }
  const fs::path& file() const { return file_; }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(file_.string(), 0, key + ": " + what);
  }

  // The value at a dotted path ("calibration.camera.intrinsics"); nullptr when absent.
  const json* find(const std::string& path) const {
    const json* node = &root_;
    std::size_t start = 0;
    while (start <= path.size()) {
      const std::size_t dot = path.find('.', start);
      const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (!node->is_object()) return nullptr;
      const auto it = node->find(key);
      if (it == node->end()) return nullptr;
      node = &*it;
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    return node;
  }
  const json& require(const std::string& path) const {
    const json* node = find(path);
    if (node == nullptr) fail(path, "missing");
    return *node;
  }
  double number(const std::string& path) const {
    const json& v = require(path);
    if (!v.is_number() || !std::isfinite(v.get<double>())) fail(path, "expected a finite number");
    return v.get<double>();
  }
  int integer(const std::string& path, int min_value) const {
    const json& v = require(path);
    if (!v.is_number_integer() || v.get<long long>() < min_value || v.get<long long>() > 1000000) {
      fail(path, "expected an integer of at least " + std::to_string(min_value));
    }
    return v.get<int>();
  }
  Eigen::Vector3d vector3(const json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != 3) fail(path, "expected [x, y, z]");
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      const json& c = v[static_cast<std::size_t>(i)];
      if (!c.is_number() || !std::isfinite(c.get<double>())) fail(path, "expected three finite numbers");
      out[i] = c.get<double>();
    }
    return out;
  }
  // A rigid transform: "<path>.matrix", row-major 4×4 with a rotation block and [0 0 0 1].
  Eigen::Isometry3d transform(const std::string& path) const {
    const std::string key = path + ".matrix";
    const json& m = require(key);
    if (!m.is_array() || m.size() != 4) fail(key, "expected a 4×4 matrix (4 rows)");
    Eigen::Matrix4d t;
    for (int r = 0; r < 4; ++r) {
      const json& row = m[static_cast<std::size_t>(r)];
      if (!row.is_array() || row.size() != 4) fail(key, "expected a 4×4 matrix (rows of 4)");
      for (int c = 0; c < 4; ++c) {
        const json& x = row[static_cast<std::size_t>(c)];
        if (!x.is_number() || !std::isfinite(x.get<double>())) fail(key, "expected finite numbers");
        t(r, c) = x.get<double>();
      }
    }
    const Eigen::Matrix3d rot = t.topLeftCorner<3, 3>();
    const bool rigid = (rot * rot.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
                       std::abs(rot.determinant() - 1.0) < 1e-6 &&
                       (t.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() < 1e-12;
    if (!rigid) fail(key, "not a rigid transform (rotation and translation, last row 0 0 0 1)");
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = rot;
    out.translation() = t.topRightCorner<3, 1>();
    return out;
  }

 private:
  fs::path file_;
  json root_;
};

FrameCamera read_camera(const JsonFile& j, const std::string& name) {
  const std::string base = "calibration." + name;
  FrameCamera c;
  PinholeIntrinsics& k = c.intrinsics;
  k.width_px = j.integer(base + ".intrinsics.width_px", 1);
  k.height_px = j.integer(base + ".intrinsics.height_px", 1);
  k.fx_px = j.number(base + ".intrinsics.fx_px");
  k.fy_px = j.number(base + ".intrinsics.fy_px");
  k.cx_px = j.number(base + ".intrinsics.cx_px");
  k.cy_px = j.number(base + ".intrinsics.cy_px");
  if (!(k.fx_px > 0) || !(k.fy_px > 0)) j.fail(base + ".intrinsics", "focal lengths must be positive");
  c.body_from_optical = j.transform(base + ".body_from_optical");
  c.optical_from_radar = j.transform(base + ".optical_from_radar");
  return c;
}

std::vector<PersonBox> read_people(const JsonFile& j) {
  std::vector<PersonBox> people;
  const json* list = j.find("people");
  if (list == nullptr) return people;
  if (!list->is_array()) j.fail("people", "expected a list");
  for (std::size_t i = 0; i < list->size(); ++i) {
    const json& p = (*list)[i];
    const std::string key = "people[" + std::to_string(i) + "]";
    if (!p.is_object()) j.fail(key, "expected an object");
    PersonBox box;
    const auto instance = p.find("instance");
    if (instance == p.end() || !instance->is_number_integer() || instance->get<long long>() < 1 ||
        instance->get<long long>() > 65535) {
      j.fail(key + ".instance", "expected a person id from 1 to 65535");
    }
    box.instance = instance->get<int>();
    for (const char* field : {"kind", "action"}) {
      const auto it = p.find(field);
      if (it == p.end()) continue;
      if (!it->is_string()) j.fail(key + "." + field, "expected a string");
      (std::string(field) == "kind" ? box.kind : box.action) = it->get<std::string>();
    }
    const auto b = p.find("box_world_m");
    if (b == p.end() || !b->is_object() || !b->contains("min") || !b->contains("max")) {
      j.fail(key + ".box_world_m", "expected {\"min\": [x, y, z], \"max\": [x, y, z]}");
    }
    box.min_world_m = j.vector3(b->at("min"), key + ".box_world_m.min");
    box.max_world_m = j.vector3(b->at("max"), key + ".box_world_m.max");
    if ((box.max_world_m.array() < box.min_world_m.array()).any()) j.fail(key + ".box_world_m", "max below min");
    people.push_back(std::move(box));
  }
  return people;
}

// The scene's name and tags from DIR/scene.yaml, when frame.json lacks them.
void read_scene_yaml(const fs::path& file, FrameData& data, bool need_name, bool need_tags) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return;
  try {
    const YAML::Node scene = YAML::LoadFile(file.string());
    if (need_name && scene["name"] && scene["name"].IsScalar()) data.scene = scene["name"].as<std::string>();
    if (need_tags && scene["tags"]) {
      const YAML::Node tags = scene["tags"];
      if (!tags.IsMap()) throw InputError(file.string(), tags.Mark().line + 1, "tags: expected a map of strings");
      for (const auto& kv : tags) {
        if (!kv.second.IsScalar()) {
          throw InputError(file.string(), kv.second.Mark().line + 1, "tags: expected a map of strings");
        }
        data.scene_tags[kv.first.as<std::string>()] = kv.second.as<std::string>();
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(), e.mark.line >= 0 ? e.mark.line + 1 : 0, "not valid YAML: " + e.msg);
  }
}

void require_size(const fs::path& file, int width, int height, const PinholeIntrinsics& k, const std::string& camera) {
  if (width == k.width_px && height == k.height_px) return;
  throw InputError(file.string(), 0,
                   file.filename().string() + " is " + size_text(width, height) + " but frame.json says " +
                       size_text(k.width_px, k.height_px) + " (the " + camera + " camera)");
}

// What frame.json says: the rig, the ego pose, the time, the scene and its people.
void read_frame_metadata(const JsonFile& j, FrameData& data) {
  data.calibration.thermal = read_camera(j, "thermal");
  data.calibration.camera = read_camera(j, "camera");
  if (j.find("calibration.body_from_radar")) data.calibration.body_from_radar = j.transform("calibration.body_from_radar");
  data.world_from_body = j.transform("ego.world_from_body");
  if (j.find("time_s")) data.time_s = j.number("time_s");
  if (const json* scene = j.find("scene")) {
    if (!scene->is_string()) j.fail("scene", "expected a string");
    data.scene = scene->get<std::string>();
  }
  if (const json* tags = j.find("scene_tags")) {
    if (!tags->is_object()) j.fail("scene_tags", "expected an object of strings");
    for (const auto& [key, value] : tags->items()) {
      if (!value.is_string()) j.fail("scene_tags." + key, "expected a string");
      data.scene_tags[key] = value.get<std::string>();
    }
  }
  data.people = read_people(j);
}

fs::path require_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(file.string(), 0, "missing (radar4d simulate writes it)");
  return file;
}

}  // namespace

std::string describe_frames(const std::vector<int>& frames) {
  if (frames.empty()) return "none";
  std::string out;
  std::size_t i = 0;
  while (i < frames.size()) {
    std::size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += std::to_string(frames[i]);
    if (j > i) out += "–" + std::to_string(frames[j]);
    i = j + 1;
  }
  return out;
}

std::vector<int> frames_in(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string(), 0, "no such folder");
  const fs::path frames = dir / "frames";
  if (!fs::is_directory(frames, ec)) {
    throw InputError(dir.string(), 0, "not a radar4d simulate output folder (it has no frames/ folder)");
  }
  std::vector<int> out;
  for (const auto& entry : fs::directory_iterator(frames, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.size() > 9 || !entry.is_directory()) continue;
    if (!std::all_of(name.begin(), name.end(), [](unsigned char c) { return std::isdigit(c) != 0; })) continue;
    out.push_back(std::stoi(name));
  }
  if (ec) throw InputError(frames.string(), 0, "cannot list the folder: " + ec.message());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

FrameData frame_from_memory(const nlohmann::json& frame_json, int frame, Rgb8Image camera, TemperatureImage thermal,
                            LabelImage labels, std::vector<RadarPoint> radar_points, std::optional<cv::Mat1b> mask_pred) {
  FrameData data;
  data.frame = frame;
  read_frame_metadata(JsonFile(frame_json, "frame " + std::to_string(frame)), data);
  data.camera = std::move(camera);
  data.thermal = std::move(thermal);
  data.labels = std::move(labels);
  data.radar_points = std::move(radar_points);
  data.mask_pred = std::move(mask_pred);
  return data;
}

FrameData read_frame(const fs::path& dir, int frame) {
  const std::vector<int> frames = frames_in(dir);
  if (!std::binary_search(frames.begin(), frames.end(), frame)) {
    throw InputError(dir.string(), 0,
                     "no frame " + std::to_string(frame) + " (it has " +
                         (frames.empty() ? std::string("no frames") : describe_frames(frames)) + ")");
  }
  FrameData data;
  data.run_folder = dir;
  data.frame = frame;
  data.folder = dir / "frames" / frame_folder_name(frame);
  std::error_code ec;
  if (!fs::is_directory(data.folder, ec)) {
    // A folder named without the zero padding ("12" instead of "000012").
    for (const auto& entry : fs::directory_iterator(dir / "frames", ec)) {
      const std::string name = entry.path().filename().string();
      if (entry.is_directory() && !name.empty() &&
          std::all_of(name.begin(), name.end(), [](unsigned char c) { return std::isdigit(c) != 0; }) &&
          std::stoi(name) == frame) {
        data.folder = entry.path();
        break;
      }
    }
  }

  const JsonFile j(require_file(data.folder / "frame.json"));
  read_frame_metadata(j, data);
  if (data.scene.empty() || !j.find("scene_tags")) {
    read_scene_yaml(dir / "scene.yaml", data, data.scene.empty(), !j.find("scene_tags"));
  }

  const fs::path camera_png = require_file(data.folder / "camera.png");
  data.camera = infer::read_rgb8_png(camera_png);
  require_size(camera_png, data.camera.width_px, data.camera.height_px, data.calibration.camera.intrinsics, "color");

  const fs::path thermal_png = require_file(data.folder / "thermal.png");
  data.thermal = infer::read_temperature_png(thermal_png);
  require_size(thermal_png, data.thermal.width_px, data.thermal.height_px, data.calibration.thermal.intrinsics,
               "thermal");

  const fs::path labels_png = require_file(data.folder / "labels.png");
  data.labels = infer::read_label_png(labels_png);
  require_size(labels_png, data.labels.width_px, data.labels.height_px, data.calibration.thermal.intrinsics, "thermal");

  data.radar_points = infer::read_radar_pcd(require_file(data.folder / "radar.pcd"));

  const fs::path mask_png = data.folder / "mask_pred.png";
  if (fs::exists(mask_png, ec)) {
    // 8-bit single-channel, person 255 (written by inference; any size, e.g. the 128×128 EA mask).
    const infer::Gray8Pixels mask = infer::read_gray8_png(mask_png, "mask (person 255, background 0)");
    data.mask_pred = cv::Mat1b(mask.height_px, mask.width_px);
    std::copy(mask.samples.begin(), mask.samples.end(), data.mask_pred->begin());
  }
  return data;
}

}  // namespace radar4d::render
