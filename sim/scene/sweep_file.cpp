#include "sim/scene/sweep_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <string_view>

#include "core/error.hpp"
#include "sim/scene/yaml_reader.hpp"

namespace radar4d::sim {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxPoints = 1000;

// "people[0].position_m[0]" → {"people", 0, "position_m", 0}; a segment is a map key or an index.
struct KeySegment {
  std::string key;  // empty for an index
  std::size_t index = 0;
};

std::optional<std::vector<KeySegment>> parse_key_path(const std::string& path) {
  std::vector<KeySegment> segments;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) return std::nullopt;
      const std::string digits = path.substr(i + 1, close - i - 1);
      for (char c : digits) {
        if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
      }
      if (digits.size() > 6) return std::nullopt;
      segments.push_back({"", static_cast<std::size_t>(std::stoul(digits))});
      i = close + 1;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) return std::nullopt;
      }
      continue;
    }
    std::size_t end = i;
    while (end < path.size() && path[end] != '.' && path[end] != '[') ++end;
    if (end == i) return std::nullopt;
    segments.push_back({path.substr(i, end - i), 0});
    i = end;
    if (i < path.size() && path[i] == '.') {
      ++i;
      if (i == path.size()) return std::nullopt;
    }
  }
  if (segments.empty() || segments.front().key.empty()) return std::nullopt;
  return segments;
}

// The node at `segments` in `root` (a deep copy of the base scene). The last map key may be new
// (a default the base leaves out); everything above it, and every index, must exist.
YAML::Node node_at(YAML::Node root, const std::vector<KeySegment>& segments, const std::string& path, std::string& error) {
  YAML::Node node = root;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const KeySegment& segment = segments[s];
    const bool last = s + 1 == segments.size();
    if (!segment.key.empty()) {
      if (!node.IsMap()) {
        error = path + ": '" + segment.key + "' is not inside a mapping in the base scene";
        return {};
      }
      if (!node[segment.key] && !last) {
        error = path + ": the base scene has no '" + segment.key + "'";
        return {};
      }
      node.reset(node[segment.key]);
    } else {
      if (!node.IsSequence() || segment.index >= node.size()) {
        error = path + ": index " + std::to_string(segment.index) + " is outside the base scene's list" +
                (node.IsSequence() ? " of " + std::to_string(node.size()) : std::string());
        return {};
      }
      node.reset(node[segment.index]);
    }
  }
  return node;
}

// Applies one axis value to a copy of the scene: `value` replaces the node, or with `take` the
// list keeps its first `take` items.
struct AxisSpec {
  std::string key;
  std::vector<KeySegment> segments;
  std::vector<YAML::Node> values;   // for values
  std::vector<std::size_t> takes;   // for take
  std::vector<int> value_lines;     // per value, its line in the sweep file
  int line = 0;
};

bool apply(YAML::Node scene, const AxisSpec& axis, std::size_t value, std::string& error) {
  YAML::Node target = node_at(scene, axis.segments, axis.key, error);
  if (!error.empty()) return false;
  if (!axis.takes.empty()) {
    if (!target.IsSequence()) {
      error = axis.key + ": take needs a list in the base scene";
      return false;
    }
    if (axis.takes[value] > target.size()) {
      error = axis.key + ": take " + std::to_string(axis.takes[value]) + " but the base scene's list has " +
              std::to_string(target.size());
      return false;
    }
    YAML::Node kept(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < axis.takes[value]; ++i) kept.push_back(YAML::Clone(target[i]));
    target = kept;
    return true;
  }
  target = YAML::Clone(axis.values[value]);
  return true;
}

std::string shown_text(const YAML::Node& value) {
  if (value.IsScalar()) return value.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << value;
  return out.c_str();
}

}  // namespace

bool is_sweep_file(const std::string& file) {
  try {
    const YAML::Node root = YAML::LoadFile(file);
    return root.IsMap() && root["base"] && root["vary"];
  } catch (const std::exception&) {
    return false;
  }
}

Sweep load_sweep(const std::string& file, const SceneLoadOptions& options) {
  const YamlDocument doc = YamlDocument::load(file);
  YamlMap root(doc, doc.root(), "");
  const YAML::Node version = root.required("version");
  if (yaml_integer(doc, version, "version") != 1) doc.fail(version, "version: unsupported sweep version (this build reads 1)");
  Sweep sweep;
  sweep.file = file;
  const YAML::Node base_node = root.required("base");
  const fs::path base_rel = yaml_string(doc, base_node, "base");
  sweep.base = (base_rel.is_absolute() ? base_rel : fs::path(file).parent_path() / base_rel).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(sweep.base, ec)) doc.fail(base_node, "base: no such scene file " + sweep.base.string());
  if (auto frames = root.optional("frames")) {
    const long long n = yaml_integer(doc, *frames, "frames");
    if (n < 1 || n > 100000) doc.fail(*frames, "frames: must lie in [1, 100000]");
    sweep.frames = static_cast<int>(n);
  }
  const YAML::Node vary_node = root.required("vary");
  const YAML::Node& vary = yaml_sequence(doc, vary_node, "vary");
  root.finish();
  if (vary.size() == 0) doc.fail(vary, "vary: needs at least one entry");

  std::vector<AxisSpec> specs;
  for (std::size_t a = 0; a < vary.size(); ++a) {
    const std::string where = "vary[" + std::to_string(a) + "]";
    YamlMap entry(doc, vary[a], where);
    AxisSpec spec;
    spec.line = entry.line();
    spec.key = entry.require_string("key");
    const auto segments = parse_key_path(spec.key);
    if (!segments) doc.fail(vary[a], where + ".key: '" + spec.key + "' is not a key path like people[0].position_m[0]");
    spec.segments = *segments;
    SweepAxis axis;
    axis.key = spec.key;
    axis.label = entry.get_string("label", spec.key);
    const auto values = entry.optional("values");
    const auto take = entry.optional("take");
    if (values.has_value() == take.has_value()) doc.fail(vary[a], where + ": give either values or take");
    if (values) {
      for (const YAML::Node& v : yaml_sequence(doc, *values, where + ".values")) {
        spec.values.push_back(v);
        spec.value_lines.push_back(v.Mark().line + 1);
        axis.shown.push_back(shown_text(v));
      }
    } else {
      for (const YAML::Node& t : yaml_sequence(doc, *take, where + ".take")) {
        const long long n = yaml_integer(doc, t, where + ".take");
        if (n < 0 || n > 10000) doc.fail(t, where + ".take: must lie in [0, 10000]");
        spec.takes.push_back(static_cast<std::size_t>(n));
        spec.value_lines.push_back(t.Mark().line + 1);
        axis.shown.push_back(std::to_string(n));
      }
    }
    const std::size_t count = values ? spec.values.size() : spec.takes.size();
    if (count == 0) doc.fail(vary[a], where + ": no values");
    if (auto shown = entry.optional("shown")) {
      const YAML::Node& list = yaml_sequence(doc, *shown, where + ".shown");
      if (list.size() != count) {
        doc.fail(*shown, where + ".shown: " + std::to_string(list.size()) + " entries for " + std::to_string(count) + " values");
      }
      axis.shown.clear();
      for (const YAML::Node& s : list) {
        yaml_double(doc, s, where + ".shown");
        axis.shown.push_back(s.Scalar());
      }
    }
    for (std::size_t i = 0; i < count; ++i) {
      char* end = nullptr;
      const double x = std::strtod(axis.shown[i].c_str(), &end);
      const bool numeric = end != axis.shown[i].c_str() && *end == '\0' && std::isfinite(x);
      axis.plotted.push_back(numeric ? x : static_cast<double>(i));
    }
    entry.finish();
    specs.push_back(std::move(spec));
    sweep.axes.push_back(std::move(axis));
  }

  std::size_t total = 1;
  for (const SweepAxis& axis : sweep.axes) {
    total *= axis.shown.size();
    if (total > kMaxPoints) doc.fail(vary, "vary: more than " + std::to_string(kMaxPoints) + " points");
  }
  const YAML::Node base = YamlDocument::load(sweep.base.string()).root();
  for (std::size_t p = 0; p < total; ++p) {
    SweepPoint point;
    point.value_index.resize(specs.size());
    std::size_t rest = p;
    for (std::size_t a = specs.size(); a-- > 0;) {
      point.value_index[a] = rest % sweep.axes[a].shown.size();
      rest /= sweep.axes[a].shown.size();
    }
    YAML::Node scene = YAML::Clone(base);
    for (std::size_t a = 0; a < specs.size(); ++a) {
      std::string error;
      if (!apply(scene, specs[a], point.value_index[a], error)) doc.fail(specs[a].line, "vary[" + std::to_string(a) + "]: " + error);
    }
    YAML::Emitter out;
    out << scene;
    point.scene_yaml = std::string(out.c_str()) + "\n";
    // The point must be a good scene. A problem at a swept key is that value's, at its line in
    // the sweep; any other is the base scene's own (its file and line) when the base alone has
    // it, else the point's.
    sweep.points.push_back(std::move(point));
    try {
      load_scene_from_text(sweep.points.back().scene_yaml, point_label(sweep, p), sweep.base.parent_path(), options);
    } catch (const InputError& e) {
      for (std::size_t a = 0; a < specs.size(); ++a) {
        if (e.detail().rfind(specs[a].key, 0) == 0) {
          doc.fail(specs[a].value_lines[sweep.points.back().value_index[a]],
                   "point " + std::to_string(p + 1) + " (" + point_values(sweep, p) + "): " + e.detail());
        }
      }
      (void)load_scene(sweep.base.string(), options);
      throw;
    }
  }
  return sweep;
}

std::string point_values(const Sweep& sweep, std::size_t p) {
  std::string values;
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    values += (a ? ", " : "") + sweep.axes[a].label + " = " + sweep.axes[a].shown[sweep.points[p].value_index[a]];
  }
  return values;
}

std::string point_label(const Sweep& sweep, std::size_t p) {
  return sweep.file.filename().string() + ", point " + std::to_string(p + 1) + " (" + point_values(sweep, p) + ")";
}

}  // namespace radar4d::sim
