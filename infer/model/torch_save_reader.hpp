// Reading what torch.save wrote, without running code from the file.
//
// LibTorch 1.13's unpickler (torch::pickle_load) turns every collections.OrderedDict into None,
// and a state_dict is one, so it cannot read torch.save(net.state_dict(), f). This is a small
// pickle machine for what torch.save writes (protocols 2 to 5; the tensors' storages are records
// of the zip). It runs no code: a class it does not know becomes an opaque value, so the other
// entries of a training checkpoint (optimizer state, NumPy scalars) do not stop it.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace radar4d::infer {

class PickleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PickleValue;
using PickleRef = std::shared_ptr<PickleValue>;

struct PickleValue {
  enum class Kind { kNone, kBool, kInt, kFloat, kString, kBytes, kTuple, kList, kDict, kGlobal, kTensor, kOpaque };
  Kind kind = Kind::kNone;
  std::int64_t integer = 0;                              // kBool, kInt
  double real = 0.0;                                     // kFloat
  std::string text;                                      // kString, kBytes; kGlobal, kOpaque: "module.Class"
  std::vector<PickleRef> items;                          // kTuple, kList
  std::vector<std::pair<PickleRef, PickleRef>> entries;  // kDict, in insertion order
  torch::Tensor tensor;                                  // kTensor (a storage, too: its elements, flat)
};

// For messages: "an int", "a numpy.core.multiarray.scalar object".
std::string describe(const PickleValue& value);

// The value under a string key of a dict, or nullptr.
PickleRef dict_get(const PickleValue& dict, std::string_view key);

// The object torch.save (or torch::pickle_save) wrote to `file`, tensors on the CPU. InputError
// naming the file for a missing, empty, truncated, legacy-format or malformed file.
PickleRef read_torch_save(const std::filesystem::path& file);

}  // namespace radar4d::infer
