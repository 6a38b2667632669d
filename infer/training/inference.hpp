// Predictions of a checkpoint for every sample of a Dataset4d dataset (a split of it, or all):
//   OUT/<sequence>/<frame>.mask.png    8-bit, 128 × 128, person 255, background 0
//   OUT/<sequence>/<frame>.probs.npy   float32 (2, 128, 128), softmax over [background, person]
// each written to a temporary name and renamed into place. The mask is the checkpoint's decision:
// with a person threshold t (its own, infer/model/checkpoint.hpp, or the request's), person
// exactly where the person probability written is greater than float32(t) (NumPy's
// `probs[1] > t`); without one, where it is greater than the background's (NumPy's argmax, ties
// to background). A sample is a frame with its T − 1 predecessors, so the first T − 1 frames of a
// sequence get no prediction. Annotations are not needed. Everything is staged in
// OUT/.radar4d-infer-partial/ and moved into place once every prediction is written, so a bad
// frame part-way leaves no partial output.
//
// open_frame_predictor: the same prediction frame by frame from views in memory (FramePredictor).
#pragma once

#include <filesystem>
#include <memory>

#include "infer/model/network_module.hpp"

namespace radar4d::infer {

// UsageError and InputError as evaluate_tmva4d's.
InferResult infer_tmva4d(const InferRequest& request);

// NetworkModule::open_predictor.
std::unique_ptr<FramePredictor> open_frame_predictor(const std::filesystem::path& checkpoint, const RunOptions& run);

}  // namespace radar4d::infer
