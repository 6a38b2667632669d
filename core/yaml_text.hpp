// Shared by every strict YAML reader (scenes, sweeps, calibration files, golden cases): the
// documents of a text (load_yaml_documents, where yaml-cpp's own LoadAll can hang), and how YAML
// nodes appear in error messages: the 1-based line of a node and a short, printable description
// of its value.
#pragma once

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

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

// The documents of a text: YAML::LoadAll, made safe. yaml-cpp 0.7 (Debian 12's) never returns
// from LoadAll on some malformed input: a document whose first token is a ',' ("," alone, or
// "# note\n ,a: 1"): its parser yields an empty document at that token without consuming it, and
// LoadAll asks for the next document forever, allocating a node each time until memory runs out
// (upstream issue #1040, fixed in 0.8.1 by pull request #1319; found here by tests/fuzz/). So
// the documents are walked first with a handler that builds nothing, and a document that starts
// where the one before it started, the parser having made no progress, is refused at that token.
namespace yaml_detail {

// Records where each document starts; ignores everything else.
class DocumentStarts final : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;

  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace yaml_detail

// Every document of `text`, as YAML::LoadAll gives them; YAML::ParserException (a YAML::Exception
// with the mark of the token) for a text yaml-cpp cannot get past.
inline std::vector<YAML::Node> load_yaml_documents(const std::string& text) {
  {
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    yaml_detail::DocumentStarts documents;
    while (parser.HandleNextDocument(documents)) {
      const auto& starts = documents.starts;
      if (starts.size() >= 2 && starts[starts.size() - 1].pos == starts[starts.size() - 2].pos) {
        const YAML::Mark& stuck = starts.back();
        const auto at = static_cast<std::size_t>(stuck.pos);
        const std::string token =
            at < text.size() ? "'" + yaml_printable(std::string(1, text[at])) + "'" : std::string("the end");
        throw YAML::ParserException(stuck, "unexpected " + token + " where a value should start");
      }
    }
  }
  // The walk ended, so LoadAll ends too: the parser is deterministic.
  return YAML::LoadAll(text);
}

}  // namespace radar4d
