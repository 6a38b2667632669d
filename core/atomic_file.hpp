// Outputs are written to a temporary name beside the target and renamed into place, so a
// crash or an error never leaves a half-written file under the final name.
#pragma once

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include <unistd.h>

namespace radar4d {

// The temporary name used while `target` is being written.
inline std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
  // Appended, not "." + name + ".tmp": GCC 12 at -O3 warned of a memcpy bound beyond the
  // largest object size in operator+(const char*, std::string&&) (a false positive).
  std::string name = ".";
  name += target.filename().string();
  name += ".tmp";
  return target.parent_path() / name;
}

// True for a name of that form (".<name>.tmp", also with a process's own suffix such as
// ".plan.json.<pid>.tmp"): a file in flight, or left by a killed run.
inline bool is_temporary_path(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  // (No ends_with: app/rosbag_io.cpp includes this header as C++17, for the ROS headers.)
  return name.size() > 5 && name.front() == '.' && name.compare(name.size() - 4, 4, ".tmp") == 0;
}

// True when a file can be created in `folder` (a probe of this process's own, named as a
// temporary and removed again): a command refuses an output folder before its work, not after.
inline bool folder_takes_a_file(const std::filesystem::path& folder) {
  const std::filesystem::path probe = folder / (".write-probe." + std::to_string(::getpid()) + ".tmp");
  std::ofstream test(probe);
  if (!test) return false;
  test.close();
  std::error_code ignored;
  std::filesystem::remove(probe, ignored);
  return true;
}

// Renames a finished temporary file onto its target (atomic on POSIX within one filesystem).
inline void commit_temporary(const std::filesystem::path& temporary,
                             const std::filesystem::path& target) {
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    throw std::runtime_error("cannot move " + temporary.string() + " to " + target.string());
  }
}

// std::runtime_error naming the target and the system's reason (e.g. "No space left on
// device") when the bytes cannot all be written; the temporary is removed and the target, if it
// existed, is left as it was.
inline void write_file_atomically(const std::filesystem::path& target, std::string_view bytes) {
  const auto temporary = temporary_path_for(target);
  errno = 0;
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (out) out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  // The last buffer reaches the disk at close: a full disk often shows only there.
  if (out) out.close();
  if (!out) {
    const int error = errno;
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error("cannot write " + target.string() + (error != 0 ? ": " + std::string(std::strerror(error)) : ""));
  }
  commit_temporary(temporary, target);
}

}  // namespace radar4d
