// The loader side of infer/model/network_module.hpp: dlopen, no torch.
#include "infer/model/network_module.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>

namespace radar4d::infer {

std::filesystem::path network_module_path() {
  namespace fs = std::filesystem;
  if (const char* forced = std::getenv("RADAR4D_NETWORKS_MODULE"); forced != nullptr && *forced != '\0') return forced;
  constexpr const char* kFile = "libradar4d_networks.so";
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path exe_dir = ec ? fs::path(".") : exe.parent_path();
  const fs::path beside = exe_dir / kFile;  // the build tree
  if (fs::is_regular_file(beside, ec)) return beside;
  const fs::path installed = exe_dir.parent_path() / "lib" / "radar4d" / kFile;  // PREFIX/bin/radar4d
  if (fs::is_regular_file(installed, ec)) return installed;
  return beside;  // neither exists: dlopen's error names the build-tree location
}

const NetworkModule& network_module() {
  static std::once_flag once;
  static const NetworkModule* module = nullptr;
  static std::string error;
  std::call_once(once, [] {
    const std::filesystem::path file = network_module_path();
    // Kept loaded for the life of the process: the module owns torch's global state.
    void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      error = "cannot load the TMVA4D network module " + file.string() + ": " + (why ? why : "unknown error");
      return;
    }
    using Entry = const NetworkModule* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, "radar4d_network_module"));
    if (entry == nullptr) {
      error = "the network module " + file.string() + " has no radar4d_network_module entry";
      return;
    }
    module = entry();
  });
  if (module == nullptr) throw std::runtime_error(error);
  return *module;
}

}  // namespace radar4d::infer
