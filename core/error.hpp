// The error policy, written once. User input that is wrong (a scene, a mesh, a point cloud,
// a flag) raises InputError carrying the file and line; the CLI prints it as
// "radar4d: error: <file>[:<line>]: <what>" and exits with code 2. Broken invariants inside
// the program raise std::logic_error (exit code 1). Expected misses are std::optional.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace radar4d {

class InputError : public std::runtime_error {
 public:
  // line is 1-based; 0 means the error has no line (a binary file, a missing file).
  InputError(std::string file, int line, std::string what)
      : std::runtime_error(format(file, line, what)),
        file_(std::move(file)),
        line_(line),
        what_(std::move(what)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& detail() const { return what_; }

  static std::string format(const std::string& file, int line, const std::string& what) {
    std::string out;
    out.reserve(file.size() + what.size() + 16);
    out.append(file);
    if (line > 0) out.append(":").append(std::to_string(line));
    if (!out.empty()) out.append(": ");
    out.append(what);
    return out;
  }

 private:
  std::string file_;
  int line_;
  std::string what_;
};

// Raised for bad command-line usage that is not tied to a file (exit code 2 as well).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace radar4d
