// Outputs are written to a temporary name beside the target and renamed into place, so a
// crash or an error never leaves a half-written file under the final name.
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

namespace radar4d {

// The temporary name used while `target` is being written.
inline std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
  return target.parent_path() / ("." + target.filename().string() + ".tmp");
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

inline void write_file_atomically(const std::filesystem::path& target, std::string_view bytes) {
  const auto temporary = temporary_path_for(target);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  }
  commit_temporary(temporary, target);
}

}  // namespace radar4d
