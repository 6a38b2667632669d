#include "sim/scene/yaml_reader.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/yaml_text.hpp"

namespace radar4d::sim {
namespace {

// A quoted scalar ("1") is a string in YAML, even when its text looks like a number.
bool is_quoted(const YAML::Node& node) { return node.Tag() == "!"; }

// YAML 1.2 spells the special floats .nan, .inf and -.inf (any case of the letters).
bool is_yaml_special_float(std::string text) {
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) text.erase(0, 1);
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text == ".nan" || text == ".inf";
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i) out += ", ";
    out += items[i];
  }
  return out;
}

}  // namespace

YamlDocument YamlDocument::load(const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(file, 0, std::filesystem::exists(file, ec) ? "not a regular file" : "no such file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), file);
}

YamlDocument YamlDocument::parse(const std::string& text, const std::string& file_for_messages) {
  try {
    std::vector<YAML::Node> documents = load_yaml_documents(text);
    if (documents.size() > 1) {
      throw InputError(file_for_messages, YamlDocument::line_of(documents[1]),
                       "a scene file holds one YAML document, this one holds " + std::to_string(documents.size()));
    }
    return YamlDocument(documents.empty() ? YAML::Node() : documents.front(), file_for_messages);
  } catch (const YAML::Exception& e) {
    throw InputError(file_for_messages, e.mark.is_null() ? 0 : e.mark.line + 1,
                     "invalid YAML: " + e.msg);
  }
}

int YamlDocument::line_of(const YAML::Node& node) { return yaml_line_of(node); }

void YamlDocument::fail(const YAML::Node& at, const std::string& what) const {
  throw InputError(file_, line_of(at), what);
}

void YamlDocument::fail(int line, const std::string& what) const { throw InputError(file_, line, what); }

YamlMap::YamlMap(const YamlDocument& doc, const YAML::Node& node, std::string path)
    : doc_(doc), node_(node), path_(std::move(path)) {
  if (!node_.IsMap()) {
    doc_.fail(node_, (path_.empty() ? std::string("the file") : path_) + ": expected a mapping, got " +
                         yaml_describe(node_));
  }
  std::set<std::string> seen;
  for (const auto& item : node_) {
    if (!item.first.IsScalar()) doc_.fail(item.first, path_of("") + "keys must be plain words");
    const std::string key = item.first.Scalar();
    if (!seen.insert(key).second) doc_.fail(item.first, "duplicate key '" + path_of(key) + "'");
    keys_.push_back(key);
  }
}

std::string YamlMap::path_of(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  if (key.empty()) return path_ + ": ";
  return path_ + "." + std::string(key);
}

bool YamlMap::has(std::string_view key) const {
  const YAML::Node& map = node_;
  return static_cast<bool>(map[std::string(key)]);
}

std::optional<YAML::Node> YamlMap::optional(std::string_view key) {
  used_.insert(std::string(key));
  const YAML::Node& map = node_;  // const access: a missing key must not be created
  const YAML::Node value = map[std::string(key)];
  if (!value) return std::nullopt;
  return value;
}

YAML::Node YamlMap::required(std::string_view key) {
  auto value = optional(key);
  if (!value) doc_.fail(node_, "missing required key '" + path_of(key) + "'");
  return *value;
}

void YamlMap::finish(std::initializer_list<std::string_view> also_allowed) const {
  for (auto key : also_allowed) used_.insert(std::string(key));
  for (const auto& item : node_) {
    const std::string key = item.first.Scalar();
    if (used_.count(key)) continue;
    std::vector<std::string> expected(used_.begin(), used_.end());
    doc_.fail(item.first, "unknown key '" + path_of(key) + "' (expected one of: " + join(expected) + ")");
  }
}

double YamlMap::get_double(std::string_view key, double fallback) {
  auto v = optional(key);
  return v ? yaml_double(doc_, *v, path_of(key)) : fallback;
}
double YamlMap::require_double(std::string_view key) { return yaml_double(doc_, required(key), path_of(key)); }
int YamlMap::get_int(std::string_view key, int fallback) {
  auto v = optional(key);
  if (!v) return fallback;
  const long long value = yaml_integer(doc_, *v, path_of(key));
  if (value < -2147483647LL || value > 2147483647LL) doc_.fail(*v, path_of(key) + ": integer out of range");
  return static_cast<int>(value);
}
bool YamlMap::get_bool(std::string_view key, bool fallback) {
  auto v = optional(key);
  return v ? yaml_bool(doc_, *v, path_of(key)) : fallback;
}
std::string YamlMap::get_string(std::string_view key, const std::string& fallback) {
  auto v = optional(key);
  return v ? yaml_string(doc_, *v, path_of(key)) : fallback;
}
std::string YamlMap::require_string(std::string_view key) { return yaml_string(doc_, required(key), path_of(key)); }
Eigen::Vector3d YamlMap::get_vec3(std::string_view key, const Eigen::Vector3d& fallback) {
  auto v = optional(key);
  return v ? yaml_vec3(doc_, *v, path_of(key)) : fallback;
}
Eigen::Vector3d YamlMap::require_vec3(std::string_view key) { return yaml_vec3(doc_, required(key), path_of(key)); }

double yaml_double(const YamlDocument& doc, const YAML::Node& node, const std::string& what) {
  if (!node.IsScalar() || is_quoted(node)) doc.fail(node, what + ": expected a number, got " + (node.IsScalar() ? "the string " : "") + yaml_describe(node));
  const std::string& text = node.Scalar();
  if (is_yaml_special_float(text)) doc.fail(node, what + ": expected a finite number, got '" + text + "'");
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    doc.fail(node, what + ": expected a number, got " + yaml_describe(node));
  }
  if (!std::isfinite(value)) doc.fail(node, what + ": expected a finite number, got '" + text + "'");
  return value;
}

long long yaml_integer(const YamlDocument& doc, const YAML::Node& node, const std::string& what) {
  if (!node.IsScalar() || is_quoted(node)) doc.fail(node, what + ": expected an integer, got " + (node.IsScalar() ? "the string " : "") + yaml_describe(node));
  const std::string& text = node.Scalar();
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    doc.fail(node, what + ": expected an integer, got " + yaml_describe(node));
  }
  return value;
}

std::uint64_t yaml_unsigned(const YamlDocument& doc, const YAML::Node& node, const std::string& what) {
  if (!node.IsScalar() || is_quoted(node)) doc.fail(node, what + ": expected an unsigned integer, got " + (node.IsScalar() ? "the string " : "") + yaml_describe(node));
  const std::string& text = node.Scalar();
  char* end = nullptr;
  errno = 0;
  const unsigned long long value = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || end != text.c_str() + text.size() || errno == ERANGE) {
    doc.fail(node, what + ": expected an unsigned integer, got " + yaml_describe(node));
  }
  return value;
}

bool yaml_bool(const YamlDocument& doc, const YAML::Node& node, const std::string& what) {
  if (node.IsScalar() && !is_quoted(node)) {
    const std::string& text = node.Scalar();
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
  }
  doc.fail(node, what + ": expected true or false, got " + yaml_describe(node));
}

std::string yaml_string(const YamlDocument& doc, const YAML::Node& node, const std::string& what) {
  if (!node.IsScalar() || node.Scalar().empty()) {
    doc.fail(node, what + ": expected a non-empty string, got " + yaml_describe(node));
  }
  return node.Scalar();
}

Eigen::Vector3d yaml_vec3(const YamlDocument& doc, const YAML::Node& node, const std::string& what) {
  if (!node.IsSequence() || node.size() != 3) {
    doc.fail(node, what + ": expected a list of 3 numbers, got " +
                       (node.IsSequence() ? "a list of " + std::to_string(node.size()) : yaml_describe(node)));
  }
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = yaml_double(doc, node[i], what + "[" + std::to_string(i) + "]");
  return out;
}

const YAML::Node& yaml_sequence(const YamlDocument& doc, const YAML::Node& node, const std::string& what) {
  if (!node.IsSequence()) doc.fail(node, what + ": expected a list, got " + yaml_describe(node));
  return node;
}

}  // namespace radar4d::sim
