// Helpers for the CLI and file-format tests: running the built radar4d binary with a time
// limit, reading files as bytes, and listing an output tree.
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/test_support.hpp"

namespace radar4d::testing {

// Runs `radar4d <args>` (args already quoted as the shell needs) under a time limit, so a hang
// fails the test (exit code 124) instead of blocking the suite.
inline CommandResult run_radar4d(const std::string& args, int timeout_s = 120) {
  return run_command("timeout -k 5 " + std::to_string(timeout_s) + " " + quote(RADAR4D_BINARY) + " " + args);
}

inline std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every regular file under `root`, as paths relative to it (generic form), sorted.
inline std::vector<std::string> list_tree(const fs::path& root) {
  std::vector<std::string> files;
  if (!fs::exists(root)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.is_regular_file()) files.push_back(fs::relative(entry.path(), root).generic_string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The tree as relative path -> file bytes.
inline std::map<std::string, std::string> read_tree(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& file : list_tree(root)) out[file] = read_bytes(root / file);
  return out;
}

// Splits on '\n'; a trailing newline does not give an extra empty line.
inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

}  // namespace radar4d::testing
