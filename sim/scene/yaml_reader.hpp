// Strict reading of YAML: every key must be known, every value of the right type and finite,
// duplicate keys are errors, and every error names the file and line (InputError).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace radar4d::sim {

// A parsed YAML file and the name to print for it.
class YamlDocument {
 public:
  // Reads and parses `file`; InputError when it cannot be read or is not valid YAML.
  static YamlDocument load(const std::string& file);
  static YamlDocument parse(const std::string& text, const std::string& file_for_messages);

  const YAML::Node& root() const { return root_; }
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const;
  [[noreturn]] void fail(int line, const std::string& what) const;
  static int line_of(const YAML::Node& node);  // 1-based, 0 when unknown

 private:
  YamlDocument(YAML::Node root, std::string file) : root_(std::move(root)), file_(std::move(file)) {}
  YAML::Node root_;
  std::string file_;
};

// A mapping whose keys are checked off as they are read; finish() rejects what was not read.
class YamlMap {
 public:
  // `path` names the mapping in messages ("world[0].transform"); empty for the root.
  YamlMap(const YamlDocument& doc, const YAML::Node& node, std::string path);

  bool has(std::string_view key) const;
  std::optional<YAML::Node> optional(std::string_view key);
  YAML::Node required(std::string_view key);
  // The unknown keys are errors, each listed against the keys that were expected.
  void finish(std::initializer_list<std::string_view> also_allowed = {}) const;

  std::string path_of(std::string_view key) const;
  int line() const { return YamlDocument::line_of(node_); }
  const YamlDocument& doc() const { return doc_; }
  const YAML::Node& node() const { return node_; }

  double get_double(std::string_view key, double fallback);
  double require_double(std::string_view key);
  int get_int(std::string_view key, int fallback);
  bool get_bool(std::string_view key, bool fallback);
  std::string get_string(std::string_view key, const std::string& fallback);
  std::string require_string(std::string_view key);
  Eigen::Vector3d get_vec3(std::string_view key, const Eigen::Vector3d& fallback);
  Eigen::Vector3d require_vec3(std::string_view key);

 private:
  const YamlDocument& doc_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::string> keys_;  // in file order
  mutable std::set<std::string, std::less<>> used_;
};

// Scalar conversions with messages naming `what` (the key path).
double yaml_double(const YamlDocument& doc, const YAML::Node& node, const std::string& what);
long long yaml_integer(const YamlDocument& doc, const YAML::Node& node, const std::string& what);
std::uint64_t yaml_unsigned(const YamlDocument& doc, const YAML::Node& node, const std::string& what);
bool yaml_bool(const YamlDocument& doc, const YAML::Node& node, const std::string& what);
std::string yaml_string(const YamlDocument& doc, const YAML::Node& node, const std::string& what);
Eigen::Vector3d yaml_vec3(const YamlDocument& doc, const YAML::Node& node, const std::string& what);
// A sequence (checked), for iteration.
const YAML::Node& yaml_sequence(const YamlDocument& doc, const YAML::Node& node, const std::string& what);

}  // namespace radar4d::sim
