// Shared helpers for the tests: temporary folders, small meshes written as OBJ, scene files,
// and running the radar4d binary as a user would.
#pragma once

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace radar4d::testing {

namespace fs = std::filesystem;

// A fresh folder under the system temp dir, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "radar4d-test-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

inline void write_text(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << text;
}

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A flat rectangle in the model's y–z plane at x = 0, centred on the origin, width along y,
// height along z, normal −x (facing a radar that looks along +x), one material.
inline std::string plate_obj(double width_m, double height_m, const std::string& material = "metal") {
  const double w = width_m / 2, h = height_m / 2;
  std::ostringstream s;
  s << "# test plate\nusemtl " << material << "\n";
  s << "v 0 " << -w << " " << -h << "\n";
  s << "v 0 " << w << " " << -h << "\n";
  s << "v 0 " << w << " " << h << "\n";
  s << "v 0 " << -w << " " << h << "\n";
  s << "f 1 3 2\nf 1 4 3\n";
  return s.str();
}

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs a shell command, capturing stdout and stderr separately.
inline CommandResult run_command(const std::string& command) {
  const fs::path dir = fs::temp_directory_path();
  const std::string tag = std::to_string(getpid()) + "-" + std::to_string(std::random_device{}());
  const fs::path out_file = dir / ("radar4d-out-" + tag), err_file = dir / ("radar4d-err-" + tag);
  const std::string full = "(" + command + ") >" + out_file.string() + " 2>" + err_file.string();
  const int status = std::system(full.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  result.out = read_text(out_file);
  result.err = read_text(err_file);
  std::error_code ec;
  fs::remove(out_file, ec);
  fs::remove(err_file, ec);
  return result;
}

inline std::string quote(const fs::path& p) { return "'" + p.string() + "'"; }

// Caps this process's address space (for a child that reads a hostile file, so a runaway
// allocation fails there). Not under AddressSanitizer, which reserves terabytes of address space
// for its shadow memory and fails its first allocation under such a cap ("Failed to mmap"): the
// sanitized test run checks the memory errors, the main build this cap.
inline void limit_address_space(rlim_t bytes) {
#if defined(__SANITIZE_ADDRESS__)
  (void)bytes;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  (void)bytes;
#else
  rlimit as{bytes, bytes};
  setrlimit(RLIMIT_AS, &as);
#endif
#else
  rlimit as{bytes, bytes};
  setrlimit(RLIMIT_AS, &as);
#endif
}

}  // namespace radar4d::testing
