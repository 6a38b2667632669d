// libFuzzer target: checkpoint import (`radar4d models import`): the torch.save reader (zip
// records, CRC-32s, the pickle machine) and the state_dict it yields, assigned to a small
// TMVA4D-CNN-1 as import does (shape checks against the network).
#include <cstddef>
#include <cstdint>

#include "infer/model/checkpoint.hpp"
#include "infer/model/torch_save_reader.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const radar4d::fuzz::FuzzFolder folder;
  static radar4d::infer::Tmva4dNet net(radar4d::infer::Tmva4dOptions{"tmva4d-cnn-1", 0.125, 2, 1});
  const auto file = folder.write("input.pt", data, size);
  radar4d::fuzz::expect_input_errors_only([&] {
    const auto tensors = radar4d::infer::read_state_dict(file);
    radar4d::infer::assign_state_dict(net, tensors, file.string());
  });
  radar4d::fuzz::expect_input_errors_only([&] { (void)radar4d::infer::read_torch_save(file); });
  return 0;
}
