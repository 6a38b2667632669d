#include "app/data_paths.hpp"

#include <cstdlib>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.hpp"

namespace radar4d::app {

namespace fs = std::filesystem;

fs::path find_data_file(const fs::path& relative, const char* what) {
  std::vector<fs::path> roots;
  if (const char* dir = std::getenv("RADAR4D_DATA_DIR"); dir != nullptr && *dir != '\0') roots.emplace_back(dir);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    roots.push_back(exe.parent_path().parent_path());
    roots.push_back(exe.parent_path().parent_path() / "share" / "radar4d");
  }
#ifdef RADAR4D_SOURCE_ROOT
  roots.emplace_back(RADAR4D_SOURCE_ROOT);
#endif
  std::string looked;
  for (const fs::path& root : roots) {
    const fs::path file = root / relative;
    if (fs::is_regular_file(file, ec)) return file;
    looked += (looked.empty() ? "" : ", ") + file.string();
  }
  throw UsageError(std::string("cannot find ") + what + ": looked for " + looked);
}

}  // namespace radar4d::app
