// TMVA4D checkpoints (infer/model/checkpoint.hpp): the native format and state_dict interchange,
// both in the zip format that torch.save writes, so Python reads what we write (torch::pickle_save)
// and we read what Python wrote (a reader of our own, below). Every way a file can be wrong ends
// as radar4d::InputError naming it.
#include "infer/model/checkpoint.hpp"

#include <torch/serialize.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "infer/metrics/decision_threshold.hpp"
#include "infer/model/torch_save_reader.hpp"

namespace radar4d::infer {
namespace {

using Kind = PickleValue::Kind;

namespace fs = std::filesystem;

constexpr std::int64_t kCheckpointVersion = 1;
// Where training checkpoints keep the network's state_dict: the public code and ours use
// "state_dict"; the other two are common PyTorch habits.
constexpr std::array<std::string_view, 3> kNestedStateDictKeys = {"state_dict", "model_state_dict", "net"};
// How many offending tensor names an error message lists.
constexpr std::size_t kNamesListed = 3;

std::string shape_text(c10::IntArrayRef sizes) {
  std::ostringstream s;
  s << "(";
  for (std::size_t d = 0; d < sizes.size(); ++d) s << (d ? ", " : "") << sizes[d];
  s << ")";
  return s.str();
}

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

std::string network_text(Tmva4dNet& net) {
  return "the " + net->variant().name + " network at width " + number_text(net->width());
}

// "a, b, c and 4 more"
std::string name_list(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size() && i < kNamesListed; ++i) text += (i ? ", " : "") + names[i];
  if (names.size() > kNamesListed) text += " and " + std::to_string(names.size() - kNamesListed) + " more";
  return text;
}

// Parameters and buffers under their state_dict names, in PyTorch's state_dict order (module by
// module in registration order, each module's parameters before its buffers).
std::vector<std::pair<std::string, torch::Tensor>> state_entries(const torch::nn::Module& net) {
  std::vector<std::pair<std::string, torch::Tensor>> entries;
  for (const auto& module : net.named_modules()) {
    const std::string prefix = module.key().empty() ? "" : module.key() + ".";
    for (const auto& p : module.value()->named_parameters(/*recurse=*/false))
      entries.emplace_back(prefix + p.key(), p.value());
    for (const auto& b : module.value()->named_buffers(/*recurse=*/false))
      entries.emplace_back(prefix + b.key(), b.value());
  }
  return entries;
}

c10::Dict<std::string, torch::Tensor> state_dict_value(const torch::nn::Module& net) {
  c10::Dict<std::string, torch::Tensor> dict;
  for (const auto& [name, tensor] : state_entries(net)) dict.insert(name, tensor.detach().cpu().contiguous());
  return dict;
}

void write_pickle(const fs::path& file, const c10::IValue& value) {
  const std::vector<char> bytes = torch::pickle_save(value);
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  write_file_atomically(file, std::string_view(bytes.data(), bytes.size()));
}

// A state_dict's tensors under their names, "module." (DataParallel) dropped, on the CPU, float
// tensors as float32 and num_batches_tracked as int64. `nested`: the dict sits inside a
// training checkpoint, whose non-tensor entries are skipped; at the top level they are errors.
std::map<std::string, torch::Tensor> state_dict_tensors(const PickleValue& dict, const std::string& file, bool nested) {
  static constexpr std::string_view kDataParallelPrefix = "module.";
  std::map<std::string, torch::Tensor> tensors;
  for (const auto& [key, value] : dict.entries) {
    if (key->kind != Kind::kString) {
      throw InputError(file, 0, "a key of the state_dict is " + describe(*key) + ", not a tensor name");
    }
    std::string name = key->text;
    if (value->kind != Kind::kTensor) {
      if (nested) continue;
      throw InputError(file, 0,
                       "entry '" + name + "' is " + describe(*value) +
                           ", not a tensor; expected a state_dict (tensor name → tensor)");
    }
    torch::Tensor tensor = value->tensor;
    if (name.rfind(kDataParallelPrefix, 0) == 0) name.erase(0, kDataParallelPrefix.size());
    if (tensor.is_floating_point()) {
      tensor = tensor.to(torch::kFloat32);
    } else if (name.ends_with("num_batches_tracked")) {
      tensor = tensor.to(torch::kInt64);
    }
    if (!tensors.emplace(name, tensor.contiguous()).second) {
      throw InputError(file, 0, "tensor " + name + " appears twice, with and without the prefix \"module.\"");
    }
  }
  if (tensors.empty()) throw InputError(file, 0, "the state_dict holds no tensors");
  return tensors;
}

bool looks_like_state_dict(const PickleValue& dict) {
  for (std::string_view key : kNestedStateDictKeys) {
    if (dict_get(dict, key)) return true;
  }
  for (const auto& [key, value] : dict.entries) {
    if (value->kind == Kind::kTensor) return true;
  }
  return false;
}

// The metadata's required entries, checked; InputError naming the file and the entry otherwise.
struct CheckpointShape {
  std::string variant;
  double width = 1.0;
  std::int64_t classes = 2;
  std::int64_t convlstm_time_padding = 1;  // absent: the spec's 1
};

CheckpointShape checked_meta(const nlohmann::json& meta, const std::string& file) {
  auto fail = [&](const std::string& what) { throw InputError(file, 0, "checkpoint metadata: " + what); };
  if (!meta.is_object()) fail("expected a JSON object");
  for (const char* key : {"variant", "width", "classes", "frames"}) {
    if (!meta.contains(key)) fail(std::string("no \"") + key + "\" entry");
  }
  if (!meta["variant"].is_string()) fail("\"variant\" must be a string");
  if (!meta["width"].is_number()) fail("\"width\" must be a number");
  // A bound, so that a damaged file cannot ask for a final layer of billions of channels.
  constexpr std::int64_t kMaxClasses = 256;
  if (!meta["classes"].is_number_integer() || meta["classes"].get<std::int64_t>() < 1 ||
      meta["classes"].get<std::int64_t>() > kMaxClasses) {
    fail("\"classes\" must be an integer from 1 to " + std::to_string(kMaxClasses));
  }
  if (!meta["frames"].is_number_integer()) fail("\"frames\" must be an integer");
  CheckpointShape shape{meta["variant"].get<std::string>(), meta["width"].get<double>(),
                        meta["classes"].get<std::int64_t>()};
  const VariantInfo* variant = nullptr;
  try {
    variant = &tmva4d_variant(shape.variant);
    scaled_channels(128, shape.width);
  } catch (const UsageError& e) {
    fail(e.what());
  }
  if (meta.contains("convlstm_time_padding")) {
    const nlohmann::json& padding = meta["convlstm_time_padding"];
    if (!padding.is_number_integer()) fail("\"convlstm_time_padding\" must be an integer");
    shape.convlstm_time_padding = padding.get<std::int64_t>();
  }
  if (shape.classes == 2) person_threshold_of(meta, file);  // a malformed "decision" fails here, at load
  else if (meta.contains(kDecisionKey)) fail("\"decision\": a person threshold needs a two-class network");
  const auto frames = meta["frames"].get<std::int64_t>();
  if (frames != variant->frames) {
    fail("\"frames\" is " + std::to_string(frames) + ", but " + variant->name + " takes " +
         std::to_string(variant->frames) + " frames");
  }
  return shape;
}

// The network the metadata describes; InputError naming the file for a padding the variant refuses.
Tmva4dNet network_of(const CheckpointShape& shape, const std::string& file) {
  try {
    return Tmva4dNet(Tmva4dOptions{shape.variant, shape.width, shape.classes, shape.convlstm_time_padding});
  } catch (const UsageError& e) {
    throw InputError(file, 0, std::string("checkpoint metadata: ") + e.what());
  }
}

// `meta` with the entries every checkpoint has, taken from the net.
nlohmann::json with_network_meta(nlohmann::json meta, Tmva4dNet& net) {
  if (!meta.is_object()) throw std::invalid_argument("checkpoint metadata must be a JSON object");
  meta["variant"] = net->variant().name;
  meta["width"] = net->width();
  meta["classes"] = net->ea_final->weight.size(0);
  meta["frames"] = net->variant().frames;
  if (net->variant().temporal == TemporalKind::kConvLstm) meta["convlstm_time_padding"] = net->convlstm_time_padding();
  return meta;
}

CheckpointSummary summary_of(Tmva4dNet& net, nlohmann::json meta) {
  CheckpointSummary summary;
  summary.variant = net->variant().name;
  summary.width = net->width();
  summary.frames = net->variant().frames;
  summary.parameters = count_trainable_parameters(*net);
  summary.tensors = static_cast<std::int64_t>(state_entries(*net).size());
  summary.meta = std::move(meta);
  return summary;
}

// Writing onto the input would replace it (the spec: never a changed input).
void refuse_overwriting_input(const fs::path& input, const fs::path& out) {
  std::error_code ec;
  if (fs::exists(out, ec) && fs::equivalent(input, out, ec)) {
    throw UsageError("--out " + out.string() + " is the input file itself; choose another name");
  }
}

}  // namespace

void save_checkpoint(const fs::path& file, Tmva4dNet& net, nlohmann::json meta) {
  c10::impl::GenericDict root(c10::StringType::get(), c10::AnyType::get());
  root.insert("format", std::string(kCheckpointFormat));
  root.insert("version", kCheckpointVersion);
  root.insert("meta", with_network_meta(std::move(meta), net).dump());
  root.insert("state_dict", state_dict_value(*net));
  write_pickle(file, root);
}

LoadedCheckpoint load_checkpoint(const fs::path& file) {
  const std::string name = file.string();
  const PickleRef root = read_torch_save(file);
  if (root->kind != Kind::kDict) throw InputError(name, 0, "holds " + describe(*root) + ", not a radar4d checkpoint");
  const PickleRef format = dict_get(*root, "format");
  if (!format) {
    if (looks_like_state_dict(*root)) {
      throw InputError(name, 0,
                       "this is a PyTorch state_dict, not a radar4d checkpoint; import it with radar4d models import");
    }
    throw InputError(name, 0, "not a radar4d checkpoint (it has no \"format\" entry)");
  }
  if (format->kind != Kind::kString || format->text != kCheckpointFormat) {
    throw InputError(name, 0,
                     std::string("not a radar4d checkpoint (its \"format\" is not \"") + kCheckpointFormat + "\")");
  }
  const PickleRef version = dict_get(*root, "version");
  if (!version || version->kind != Kind::kInt || version->integer != kCheckpointVersion) {
    throw InputError(name, 0,
                     "checkpoint version " +
                         (version && version->kind == Kind::kInt ? std::to_string(version->integer) : "missing") +
                         "; this build reads version " + std::to_string(kCheckpointVersion));
  }
  const PickleRef meta_text = dict_get(*root, "meta");
  if (!meta_text || meta_text->kind != Kind::kString) throw InputError(name, 0, "checkpoint metadata: missing");
  nlohmann::json meta = nlohmann::json::parse(meta_text->text, nullptr, /*allow_exceptions=*/false);
  if (meta.is_discarded()) throw InputError(name, 0, "checkpoint metadata: not valid JSON");
  const CheckpointShape shape = checked_meta(meta, name);
  const PickleRef state_dict = dict_get(*root, "state_dict");
  if (!state_dict || state_dict->kind != Kind::kDict)
    throw InputError(name, 0, "the checkpoint has no \"state_dict\" dict");

  Tmva4dNet net = network_of(shape, name);
  assign_state_dict(net, state_dict_tensors(*state_dict, name, /*nested=*/false), name);
  net->eval();
  return {net, std::move(meta)};
}

std::map<std::string, torch::Tensor> read_state_dict(const fs::path& file) {
  const PickleRef root = read_torch_save(file);
  if (root->kind != Kind::kDict) {
    throw InputError(file.string(), 0,
                     "holds " + describe(*root) +
                         "; expected a state_dict (torch.save(net.state_dict(), f)) or a dict holding one under "
                         "\"state_dict\"");
  }
  for (std::string_view key : kNestedStateDictKeys) {
    const PickleRef nested = dict_get(*root, key);
    if (nested && nested->kind == Kind::kDict) return state_dict_tensors(*nested, file.string(), /*nested=*/true);
  }
  return state_dict_tensors(*root, file.string(), /*nested=*/false);
}

void assign_state_dict(Tmva4dNet& net, const std::map<std::string, torch::Tensor>& tensors, const std::string& file) {
  const auto entries = state_entries(*net);
  std::vector<std::string> mismatched, missing, unexpected;
  std::set<std::string> expected;
  for (const auto& [name, target] : entries) {
    expected.insert(name);
    const auto it = tensors.find(name);
    if (it == tensors.end()) {
      missing.push_back(name);
    } else if (it->second.sizes() != target.sizes()) {
      mismatched.push_back("tensor " + name + " has shape " + shape_text(it->second.sizes()) + ", " +
                           network_text(net) + " expects " + shape_text(target.sizes()));
    } else if (it->second.scalar_type() != target.scalar_type()) {
      mismatched.push_back("tensor " + name + " has type " + std::string(c10::toString(it->second.scalar_type())) +
                           ", " + network_text(net) + " expects " + c10::toString(target.scalar_type()));
    }
  }
  for (const auto& [name, tensor] : tensors) {
    if (!expected.count(name)) unexpected.push_back(name);
  }
  if (!mismatched.empty() || !missing.empty() || !unexpected.empty()) {
    std::vector<std::string> parts;
    if (!mismatched.empty()) {
      parts.push_back(mismatched.front() + (mismatched.size() > 1
                                                ? " (and " + std::to_string(mismatched.size() - 1) + " more tensors)"
                                                : ""));
    }
    if (!missing.empty()) {
      parts.push_back(std::to_string(missing.size()) + " tensors of " + network_text(net) +
                      " are missing: " + name_list(missing));
    }
    if (!unexpected.empty()) {
      parts.push_back(std::to_string(unexpected.size()) + " tensors are not part of " + network_text(net) + ": " +
                      name_list(unexpected));
    }
    std::string message;
    for (const std::string& part : parts) message += (message.empty() ? "" : "; ") + part;
    throw InputError(file, 0, message + " (is it another variant or width?)");
  }
  torch::NoGradGuard no_grad;
  for (const auto& [name, target] : entries) target.copy_(tensors.at(name));
}

void write_state_dict(const fs::path& file, Tmva4dNet& net) { write_pickle(file, state_dict_value(*net)); }

CheckpointSummary import_checkpoint(const ImportRequest& request) {
  refuse_overwriting_input(request.state_dict, request.out);
  tmva4d_variant(request.variant);  // a bad --model or --width fails before any reading
  scaled_channels(128, request.width);
  const auto tensors = read_state_dict(request.state_dict);
  // The classes follow the state_dict's final layer (the paper's K = 2 otherwise).
  const auto final_weight = tensors.find("ea_final.weight");
  const std::int64_t classes =
      final_weight != tensors.end() && final_weight->second.dim() == 4 ? final_weight->second.size(0) : 2;
  Tmva4dNet net(Tmva4dOptions{request.variant, request.width, classes, request.convlstm_time_padding});
  assign_state_dict(net, tensors, request.state_dict.string());
  const nlohmann::json meta = with_network_meta({{"imported_from", request.state_dict.filename().string()}}, net);
  save_checkpoint(request.out, net, meta);
  return summary_of(net, meta);
}

CheckpointSummary export_checkpoint(const fs::path& checkpoint, const fs::path& out) {
  refuse_overwriting_input(checkpoint, out);
  LoadedCheckpoint loaded = load_checkpoint(checkpoint);
  write_state_dict(out, loaded.net);
  return summary_of(loaded.net, std::move(loaded.meta));
}

CheckpointSummary summarize_checkpoint(const fs::path& checkpoint) {
  LoadedCheckpoint loaded = load_checkpoint(checkpoint);
  return summary_of(loaded.net, std::move(loaded.meta));
}

}  // namespace radar4d::infer
