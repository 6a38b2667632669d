// Helpers for the CLI and file-format tests: running the built radar4d binary with a time
// limit, reading files as bytes, and listing an output tree.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/test_support.hpp"

namespace radar4d::testing {

// The shell command that runs `radar4d <args>` (args already quoted as the shell needs) under a
// time limit, so a hang fails the test (exit code 124) instead of blocking the suite.
inline std::string radar4d_command(const std::string& args, int timeout_s = 120) {
  return "timeout -k 5 " + std::to_string(timeout_s) + " " + quote(RADAR4D_BINARY) + " " + args;
}

inline CommandResult run_radar4d(const std::string& args, int timeout_s = 120) {
  return run_command(radar4d_command(args, timeout_s));
}

// The same from another working folder, for commands that name their files relative to it.
inline CommandResult run_radar4d_in(const fs::path& working_folder, const std::string& args, int timeout_s = 120) {
  return run_command("cd " + quote(working_folder) + " && " + radar4d_command(args, timeout_s));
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

// The two trees hold the same files with the same bytes (`what` names the comparison).
inline void expect_same_files(const fs::path& expected_root, const fs::path& actual_root, const std::string& what) {
  const auto expected = read_tree(expected_root);
  const auto actual = read_tree(actual_root);
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (const auto& [name, bytes] : expected) {
    ASSERT_TRUE(actual.count(name)) << what << ": " << name;
    EXPECT_TRUE(actual.at(name) == bytes) << what << ": " << name << " differs";
  }
}

// Splits on '\n'; a trailing newline does not give an extra empty line.
inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// The *.yaml files directly in `folder`, sorted: the cases of a test parameterised over a folder.
inline std::vector<fs::path> yaml_files_in(const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A test-case name from a file's stem (GoogleTest allows only letters, digits and '_').
inline std::string test_name_of(const fs::path& file) {
  std::string name = file.stem().string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

}  // namespace radar4d::testing
