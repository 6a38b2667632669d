// The TMVA4D variant table (shared/spec/tmva4d.md, "Temporal blocks" and "Parameter counts").
#include "infer/model/variants.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace radar4d::infer {

const std::vector<VariantInfo>& tmva4d_variants() {
  static const std::vector<VariantInfo> variants = {
      {"tmva4d-cnn-1", "TMVA4D-CNN-1", 1, TemporalKind::kConv2d, 0, 0, 5'498'370},
      {"tmva4d-cnn-3", "TMVA4D-CNN-3", 3, TemporalKind::kConv3d, 1, 0, 5'509'890},
      {"tmva4d-cnn-5", "TMVA4D-CNN-5", 5, TemporalKind::kConv3d, 2, 0, 7'723'650},
      {"tmva4d-cnn-7", "TMVA4D-CNN-7", 7, TemporalKind::kConv3d, 3, 0, 9'937'410},
      {"tmva4d-convlstm", "TMVA4D-ConvLSTM", 5, TemporalKind::kConvLstm, 2, 0, 132'771'458},
      {"tmva4d-intconvlstm-light", "TMVA4D-IntConvLSTM-Light", 5, TemporalKind::kIntConvLstm, 2, 64, 65'078'914},
      {"tmva4d-intconvlstm-medium", "TMVA4D-IntConvLSTM-Medium", 5, TemporalKind::kIntConvLstm, 2, 96, 97'729'986},
      {"tmva4d-intconvlstm-heavy", "TMVA4D-IntConvLSTM-Heavy", 5, TemporalKind::kIntConvLstm, 2, 128, 132'039'938},
  };
  return variants;
}

const VariantInfo& tmva4d_variant(std::string_view name) {
  for (const VariantInfo& v : tmva4d_variants()) {
    if (v.name == name) return v;
  }
  std::ostringstream known;
  for (const VariantInfo& v : tmva4d_variants()) known << (known.tellp() > 0 ? ", " : "") << v.name;
  throw UsageError("unknown model variant '" + std::string(name) + "' (known: " + known.str() + ")");
}

int scaled_channels(int full, double width) {
  if (!(width > 0.0) || !(width <= 4.0)) {
    std::ostringstream s;
    s << "model width must be in (0, 4], got " << width;
    throw UsageError(s.str());
  }
  return std::max(1, static_cast<int>(std::lround(full * width)));
}

std::string convlstm_time_padding_error(const VariantInfo& variant, std::int64_t padding) {
  if (variant.temporal == TemporalKind::kConvLstm) return padding == 0 || padding == 1 ? "" : "expected 0 or 1";
  return padding == 1 ? "" : "applies to tmva4d-convlstm only";
}

}  // namespace radar4d::infer
