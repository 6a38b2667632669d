// How YAML nodes appear in error messages, shared by every strict YAML reader (scenes, golden
// cases, sweeps): the 1-based line of a node and a short, printable description of its value.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace radar4d {

// 1-based line of a node in its file, 0 when unknown.
inline int yaml_line_of(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

// A scalar as it may be shown in a message: printable ASCII only, at most 60 characters, so
// a binary file handed over as YAML cannot garble the terminal.
inline std::string yaml_printable(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (out.size() >= 60) {
      out += "...";
      break;
    }
    out += (c >= 0x20 && c < 0x7f) ? c : '?';
  }
  return out;
}

// "nothing", "a list", "a mapping" or the quoted scalar.
inline std::string yaml_describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: return "'" + yaml_printable(node.Scalar()) + "'";
    default: return "an undefined value";
  }
}

}  // namespace radar4d
