// Training a TMVA4D variant on a Dataset4d dataset (tmva4d.md, "Training"): Adam with the
// learning rate decayed step-wise per epoch, the spec's losses with the dataset's class weights,
// flips drawn per sample, batches of one sequence in a seeded order, validation every N steps
// with the best checkpoint kept by mean Dice, and a run folder that --resume continues.
//
// The run folder:
//   best.ckpt, last.ckpt     native checkpoints (infer/model/checkpoint.hpp); their metadata
//                            carries what inference needs ("normalisation", "pcd_stats",
//                            "realization") and the run ("training": config, step, epoch, Dice)
//   last.optimizer.pt        Adam's state at last.ckpt's step (torch::serialize archive)
//   log.csv                  step,epoch,lr,train_loss,val_mean_dice,val_person_dice (one row per
//                            step; the validation columns empty where none was run)
//   curves.png               training loss and validation Dice against the step
//   summary.json             TrainResult::summary
//
// Validation Dice is the public code's: one confusion matrix over the validation samples, the
// best checkpoint chosen by the mean of the per-class Dice (background and person), person Dice
// reported beside it. Every random choice (initialisation through torch::manual_seed, batch order
// and flips counter-based from the seed, epoch and sample) is fixed by the seed, so on the CPU a
// run is reproducible byte for byte at a given thread count, and a resumed run ends where the
// uninterrupted one does.
#pragma once

#include "infer/model/network_module.hpp"

namespace radar4d::infer {

// UsageError for bad options (variant, width, frames, loss, device, realization, an occupied run
// folder without --resume); InputError naming the file for bad input (dataset, checkpoint to
// resume from).
TrainResult train_tmva4d(const TrainRequest& request);

}  // namespace radar4d::infer
