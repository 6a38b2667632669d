// TMVA4D checkpoints: the native format, and state_dict interchange with PyTorch.
//
// Native checkpoint: one file written with torch::pickle_save (the zip format of torch.save), a
// dict {"format": "radar4d-tmva4d-checkpoint", "version": 1, "meta": <JSON text>,
// "state_dict": {name: tensor}}, so Python can read it too (torch.load(f)["state_dict"] is a
// state_dict that load_state_dict takes). The JSON metadata holds the variant, width, classes
// and frames, and, for trained checkpoints, the normalisation (each view's min_val/max_val), the
// point statistics and realization of the training set, and the training state.
//
// Import accepts what torch.save wrote: a dict of tensors (torch.save(net.state_dict(), f)) or
// such a dict under "state_dict" (the public training code's checkpoints, and ours); a
// "module." prefix (DataParallel) is dropped, tensors are mapped to the CPU whatever device they
// were saved from (as torch.load(f, map_location="cpu") does), floating-point ones as float32,
// num_batches_tracked as int64. Non-tensor entries beside the tensors of a dict under
// "state_dict" (a training checkpoint's epoch, say) are skipped; in a plain state_dict they are
// errors. Export writes the plain dict in PyTorch's state_dict order.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "infer/model/network_module.hpp"
#include "infer/model/tmva4d.hpp"

namespace radar4d::infer {

inline constexpr const char* kCheckpointFormat = "radar4d-tmva4d-checkpoint";

struct LoadedCheckpoint {
  Tmva4dNet net{nullptr};
  nlohmann::json meta;  // at least "variant", "width", "classes", "frames"
};

// Writes `net` (parameters and buffers, under their state_dict names) with `meta`, a JSON object
// (variant, width, classes and frames are filled in from the net), atomically; creates the
// folder if needed.
void save_checkpoint(const std::filesystem::path& file, Tmva4dNet& net, nlohmann::json meta = nlohmann::json::object());

// Reads a native checkpoint and builds its network (on the CPU, in eval mode). InputError naming
// the file for a file that is not one (missing, truncated, not a zip, a plain state_dict, wrong
// format tag or version, bad metadata) or whose tensors do not fit its variant.
LoadedCheckpoint load_checkpoint(const std::filesystem::path& file);

// The tensors of a file written by torch.save, as a flat name → tensor map (see above).
// InputError naming the file for anything else.
std::map<std::string, torch::Tensor> read_state_dict(const std::filesystem::path& file);

// Copies `tensors` into `net`: every parameter and buffer must be present with its exact shape,
// and no other name; InputError naming `file` and the first offending names otherwise.
void assign_state_dict(Tmva4dNet& net, const std::map<std::string, torch::Tensor>& tensors, const std::string& file);

// Writes the plain state_dict of `net` (name → tensor, CPU) that torch.load reads, atomically.
void write_state_dict(const std::filesystem::path& file, Tmva4dNet& net);

// The CLI's `radar4d models import|export|show` (network_module.hpp). Import takes the classes K
// from the state_dict's ea_final; both refuse (UsageError) an output that is the input file.
CheckpointSummary import_checkpoint(const ImportRequest& request);
CheckpointSummary export_checkpoint(const std::filesystem::path& checkpoint, const std::filesystem::path& out);
CheckpointSummary summarize_checkpoint(const std::filesystem::path& checkpoint);

}  // namespace radar4d::infer
