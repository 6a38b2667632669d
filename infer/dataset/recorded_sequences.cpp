#include "infer/dataset/recorded_sequences.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/error.hpp"
#include "core/frame_naming.hpp"
#include "infer/io/png_codec.hpp"

namespace radar4d::infer {
namespace {

namespace fs = std::filesystem;

bool is_simulate_folder(const fs::path& folder) {
  std::error_code ec;
  return fs::is_directory(folder / "frames", ec) && fs::is_regular_file(folder / "frames" / "000000" / "radar.pcd", ec);
}

std::vector<fs::path> pcd_files_in(const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.is_regular_file(ec) && entry.path().extension() == ".pcd" && entry.path().filename().string()[0] != '.') {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::optional<fs::path> if_file(const fs::path& file) {
  std::error_code ec;
  if (fs::is_regular_file(file, ec)) return file;
  return std::nullopt;
}

// The scene tags a simulate folder's first frame.json carries; none when it cannot be read.
std::map<std::string, std::string> simulate_tags(const fs::path& folder) {
  std::map<std::string, std::string> tags;
  std::ifstream in(folder / "frames" / "000000" / "frame.json");
  if (!in) return tags;
  std::ostringstream s;
  s << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(s.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) return tags;
  for (const char* key : {"tags", "scene_tags"}) {
    if (j.contains(key) && j.at(key).is_object()) {
      for (const auto& [k, v] : j.at(key).items()) {
        if (v.is_string()) tags[k] = v.get<std::string>();
      }
    }
  }
  return tags;
}

std::optional<RecordedSequence> sequence_in(const fs::path& folder) {
  RecordedSequence sequence;
  sequence.folder = folder;
  sequence.name = fs::absolute(folder).lexically_normal().filename().string();
  if (sequence.name.empty()) sequence.name = fs::absolute(folder).lexically_normal().parent_path().filename().string();
  sequence.calibration = if_file(folder / "calibration.yaml");
  if (is_simulate_folder(folder)) {
    std::vector<fs::path> frame_folders;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(folder / "frames", ec)) {
      if (entry.is_directory(ec) && fs::is_regular_file(entry.path() / "radar.pcd", ec)) frame_folders.push_back(entry.path());
    }
    std::sort(frame_folders.begin(), frame_folders.end());
    for (std::size_t i = 0; i < frame_folders.size(); ++i) {
      sequence.frames.push_back({frame_folder_name(static_cast<int>(i)), frame_folders[i] / "radar.pcd",
                                 if_file(frame_folders[i] / "thermal.png"), if_file(frame_folders[i] / "labels.png")});
    }
    sequence.tags = simulate_tags(folder);
    return sequence;
  }
  const std::vector<fs::path> pcds = pcd_files_in(folder);
  if (pcds.empty()) return std::nullopt;
  for (std::size_t i = 0; i < pcds.size(); ++i) {
    const std::string stem = pcds[i].stem().string();
    sequence.frames.push_back({frame_folder_name(static_cast<int>(i)), pcds[i], if_file(folder / "thermal" / (stem + ".png")),
                               if_file(folder / "labels" / (stem + ".png"))});
  }
  return sequence;
}

}  // namespace

std::vector<RecordedSequence> find_recorded_sequences(const fs::path& pcd_dir) {
  std::error_code ec;
  if (!fs::is_directory(pcd_dir, ec)) throw InputError(pcd_dir.string(), 0, "no such folder");
  if (auto one = sequence_in(pcd_dir)) return {*one};
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(pcd_dir, ec)) {
    if (entry.is_directory(ec) && entry.path().filename().string()[0] != '.') folders.push_back(entry.path());
  }
  std::sort(folders.begin(), folders.end());
  std::vector<RecordedSequence> sequences;
  for (const fs::path& folder : folders) {
    if (auto s = sequence_in(folder)) sequences.push_back(std::move(*s));
  }
  if (sequences.empty()) {
    throw InputError(pcd_dir.string(), 0,
                     "holds no sequence: expected *.pcd files, a `radar4d simulate` folder, or folders of either");
  }
  return sequences;
}

LabelImage read_person_image(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(file.string(), 0, "no such file");
  // The bit depth decides the reader; both check the file's structure first.
  std::ifstream in(file, std::ios::binary);
  char header[25] = {};
  in.read(header, sizeof header);
  const int bit_depth = in.gcount() == sizeof header ? static_cast<unsigned char>(header[24]) : 0;
  LabelImage labels;
  if (bit_depth == 8) {
    const Gray8Pixels pixels = read_gray8_png(file, "person image");
    labels = LabelImage(pixels.width_px, pixels.height_px);
    std::copy(pixels.samples.begin(), pixels.samples.end(), labels.ids.begin());
  } else {
    const Gray16Pixels pixels = read_gray16_png(file, "person image");
    labels = LabelImage(pixels.width_px, pixels.height_px);
    labels.ids = pixels.samples;
  }
  return labels;
}

}  // namespace radar4d::infer
