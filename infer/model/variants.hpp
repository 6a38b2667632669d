// The eight TMVA4D network variants (shared/spec/tmva4d.md) as plain data, for code that must
// not include LibTorch (the CLI's `radar4d models`, configuration checks). The networks
// themselves are in infer/model/tmva4d.hpp, reached at run time through
// infer/model/network_module.hpp.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace radar4d::infer {

// How a variant's encoder turns the (B, 1, T, H, W) input of one view into (B, C, H, W).
enum class TemporalKind {
  kConv2d,       // CNN-1: one 2D ConvBlock on the single frame
  kConv3d,       // CNN-3/5/7: 1, 2 or 3 Conv3dBlocks without time padding (T → 1)
  kConvLstm,     // ConvLSTM: the CNN-5 3D block with time padding 1, then two ConvLSTM layers
  kIntConvLstm,  // IntConvLSTM-h: ConvLSTM, Conv3dBlock, ConvLSTM, Conv3dBlock, interleaved
};

struct VariantInfo {
  std::string name;        // CLI name, e.g. "tmva4d-cnn-5"
  std::string title;       // the paper's name, e.g. "TMVA4D-CNN-5"
  int frames = 0;          // T, input frames per view
  TemporalKind temporal = TemporalKind::kConv3d;
  int conv3d_blocks = 0;   // kConv3d and kConvLstm: number of Conv3dBlocks
  int lstm_hidden = 0;     // kIntConvLstm: hidden channels h at full width (64, 96, 128)
  std::int64_t paper_parameters = 0;  // the count this structure gives at width 1 (spec table)
};

// All eight, in the spec's order (CNN-1, -3, -5, -7, ConvLSTM, IntConvLSTM Light/Medium/Heavy).
const std::vector<VariantInfo>& tmva4d_variants();

// The variant called `name`; throws radar4d::UsageError naming the known variants otherwise.
const VariantInfo& tmva4d_variant(std::string_view name);

// Filters of a layer that has `full` filters at width 1: max(1, round(full · width)).
// Throws radar4d::UsageError unless 0 < width <= 4.
int scaled_channels(int full, double width);

// Why `padding` is not a ConvLSTM time padding `variant` takes ("" when it is): the 3D blocks of
// tmva4d-convlstm take 0 or 1 (infer/model/tmva4d.hpp); the other variants have only the spec's 1.
std::string convlstm_time_padding_error(const VariantInfo& variant, std::int64_t padding);

}  // namespace radar4d::infer
