// The TMVA4D networks as a module loaded at run time: libradar4d_networks.so, built beside the
// radar4d binary. LibTorch takes about 1.2 s to initialise its operator registry when a program
// starts (measured here on an empty main linked against libtorch_cpu), which every command would
// otherwise pay, `radar4d --help` included. Commands that need a network call network_module();
// nothing else loads torch.
//
// The interface is plain C++ without torch types; the module is built with the same compiler and
// standard library as the binary, in the same build.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>

namespace radar4d::infer {

class NetworkModule {
 public:
  virtual ~NetworkModule() = default;
  // Trainable parameters of `variant` at `width`, counted on a freshly built network.
  virtual std::int64_t trainable_parameters(std::string_view variant, double width) const = 0;
};

// The module file: $RADAR4D_NETWORKS_MODULE when set, else libradar4d_networks.so in the folder
// of the running executable.
std::filesystem::path network_module_path();

// Loads the module on first use (thread-safe) and returns its interface. std::runtime_error
// naming the file and dlerror()'s reason when it cannot be loaded.
const NetworkModule& network_module();

}  // namespace radar4d::infer

// The one symbol the module exports (C linkage, so dlsym finds it by this name).
extern "C" const radar4d::infer::NetworkModule* radar4d_network_module();
