// The module side of infer/model/network_module.hpp: the torch networks behind the plain
// interface. Built into libradar4d_networks.so only.
#include "infer/model/network_module.hpp"
#include "infer/model/tmva4d.hpp"

namespace radar4d::infer {
namespace {

class TorchNetworkModule final : public NetworkModule {
 public:
  std::int64_t trainable_parameters(std::string_view variant, double width) const override {
    return infer::trainable_parameters(variant, width);
  }
};

}  // namespace
}  // namespace radar4d::infer

extern "C" __attribute__((visibility("default"))) const radar4d::infer::NetworkModule* radar4d_network_module() {
  static const radar4d::infer::TorchNetworkModule module;
  return &module;
}
