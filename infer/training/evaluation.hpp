// The paper's metrics of a checkpoint on a Dataset4d split (tmva4d.md, "Metrics"): predictions
// are the argmax over the classes; one confusion matrix over every sample of the split gives
// per-class precision, recall, IoU and Dice; the same per value of each requested scene tag
// (seq_tags.json). A sample is a frame with its T − 1 predecessors, so the first T − 1 frames of
// each sequence are not evaluated ("frames" counts the samples).
//
// metrics (written atomically to metrics_out when set):
//   {"person": {"dice", "iou", "precision", "recall"}, "background": {...}, "frames": N,
//    "split": ..., "checkpoint": ..., "dataset": ...,
//    "resolution_oracle": {"threshold": t, "person": {...}},
//    "by": {tag: {value: {"person": {...}, "background": {...}, "frames": n,
//                         "resolution_oracle": {...}}}}}   (with --by)
// resolution_oracle: the person metrics of the EA view's resolution oracle on the same masks
// (infer/metrics/resolution_oracle.hpp), the most the representation allows.
// With a person threshold (the request's, else the checkpoint's; infer/metrics/decision_threshold.hpp)
// every entry also holds "decision": {"person_threshold": t, "person": {...}, "background": {...}},
// the metrics of the masks that rule gives (what infer writes), and the top one its "source"
// ("checkpoint" or "--threshold"); "person" stays the paper's argmax figure. The top level also
// holds "thresholds": [{"threshold", "person": {...}}] over person_threshold_grid(), and with
// choose_threshold_out "chosen_threshold": {"person_threshold", "person", "checkpoint"}.
// Sequences without the tag are counted under the value "(none)", so each tag's frames add up
// to N.
#pragma once

#include "infer/model/network_module.hpp"

namespace radar4d::infer {

// UsageError for an unknown split, a split without sequences, a tag no sequence has (naming the
// tags there are), a bad device or batch size; InputError naming the file for a bad checkpoint or
// dataset, or a dataset too short for the checkpoint's T.
EvalResult evaluate_tmva4d(const EvalRequest& request);

}  // namespace radar4d::infer
