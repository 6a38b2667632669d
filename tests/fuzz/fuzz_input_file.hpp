// What every fuzz target shares. The product reads users' files by path, so each input is written
// to one file of a private folder and read from there, as `radar4d` would read it. Bad input must
// surface as radar4d::InputError (exit code 2 in the CLI); any other exception escaping a target
// is a finding, which libFuzzer reports as a crash, like a sanitizer report or a timeout.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace radar4d::fuzz {

// A folder of this process under /dev/shm (memory, so millions of inputs do not wear a disk) or
// the temporary directory; removed when the process ends normally.
class FuzzFolder {
 public:
  FuzzFolder() {
    std::filesystem::path root = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    path_ = root / ("radar4d-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path_);
  }
  ~FuzzFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  FuzzFolder(const FuzzFolder&) = delete;
  FuzzFolder& operator=(const FuzzFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }

  // Writes `size` bytes to `name` in the folder, replacing what was there.
  std::filesystem::path write(const std::string& name, const std::uint8_t* data, std::size_t size) const {
    const std::filesystem::path file = path_ / name;
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return file;
  }
  std::filesystem::path write(const std::string& name, std::string_view text) const {
    return write(name, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  }

 private:
  std::filesystem::path path_;
};

// Runs `read`; InputError is the expected answer to bad input and is swallowed, everything else
// escapes to libFuzzer.
template <typename Read>
void expect_input_errors_only(Read&& read) {
  try {
    read();
  } catch (const radar4d::InputError&) {
  }
}

}  // namespace radar4d::fuzz
