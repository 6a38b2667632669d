#include "infer/io/label_png.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace radar4d::infer {
namespace {

namespace fs = std::filesystem;

constexpr std::array<unsigned char, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
// Signature, then the IHDR chunk: length, "IHDR", width, height, bit depth, colour type, ...
constexpr size_t kIhdrEnd = 8 + 4 + 4 + 13;
constexpr size_t kBitDepthAt = 24;
constexpr size_t kColorTypeAt = 25;
constexpr int kPngGray = 0;
// zlib level, pinned so the bytes do not follow OpenCV's default; label images are mostly 0 and
// compress to a few kB at any level.
constexpr int kPngCompressionLevel = 6;

[[noreturn]] void fail(const fs::path& file, const std::string& what) { throw InputError(file.string(), 0, what); }

std::string color_type_name(int color_type) {
  switch (color_type) {
    case 0: return "grayscale";
    case 2: return "RGB (3 channels)";
    case 3: return "palette-coloured";
    case 4: return "grayscale with alpha (2 channels)";
    case 6: return "RGBA (4 channels)";
    default: return "of unknown colour type " + std::to_string(color_type);
  }
}

std::vector<unsigned char> read_all(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) fail(file, "no such file (expected a 16-bit single-channel PNG label image)");
  if (!fs::is_regular_file(file, ec)) fail(file, "not a regular file (expected a 16-bit single-channel PNG label image)");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open for reading");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail(file, "cannot read");
  return bytes;
}

std::uint32_t read_be32(const unsigned char* at) {
  return (std::uint32_t{at[0]} << 24) | (std::uint32_t{at[1]} << 16) | (std::uint32_t{at[2]} << 8) | at[3];
}

// CRC-32 as PNG chunks use it (ISO 3309, polynomial 0xEDB88320, reflected).
std::uint32_t png_crc(const unsigned char* data, size_t size) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// Every chunk whole and intact up to IEND. Checked here rather than left to libpng, which
// reports a truncated or damaged file on stderr on top of the error we raise.
void check_chunks(const fs::path& file, const std::vector<unsigned char>& bytes) {
  size_t at = kPngSignature.size();
  while (true) {
    if (at + 12 > bytes.size()) fail(file, "truncated PNG (it ends before its IEND chunk)");
    const size_t length = read_be32(bytes.data() + at);
    const std::string type(reinterpret_cast<const char*>(bytes.data() + at + 4), 4);
    if (length > bytes.size() - at - 12) fail(file, "truncated PNG (chunk " + type + " runs past the end)");
    const std::uint32_t stored_crc = read_be32(bytes.data() + at + 8 + length);
    if (png_crc(bytes.data() + at + 4, length + 4) != stored_crc) fail(file, "corrupt PNG (chunk " + type + " fails its CRC)");
    if (type == "IEND") return;
    at += 12 + length;
  }
}

// The header says what the file is before any decoding, so the message can name it exactly.
void check_header(const fs::path& file, const std::vector<unsigned char>& bytes) {
  if (bytes.size() < kPngSignature.size() || std::memcmp(bytes.data(), kPngSignature.data(), kPngSignature.size()) != 0) {
    fail(file, "not a PNG file (expected a 16-bit single-channel PNG label image)");
  }
  if (bytes.size() < kIhdrEnd || std::memcmp(bytes.data() + 12, "IHDR", 4) != 0) fail(file, "truncated PNG header");
  const int bit_depth = bytes[kBitDepthAt];
  const int color_type = bytes[kColorTypeAt];
  if (color_type != kPngGray || bit_depth != 16) {
    fail(file, "PNG is " + std::to_string(bit_depth) + "-bit " + color_type_name(color_type) +
                   ", expected a 16-bit single-channel (grayscale) label image");
  }
  check_chunks(file, bytes);
}

}  // namespace

void write_label_png(const fs::path& file, const LabelImage& labels) {
  if (labels.width_px <= 0 || labels.height_px <= 0 ||
      labels.ids.size() != static_cast<size_t>(labels.width_px) * static_cast<size_t>(labels.height_px)) {
    throw std::invalid_argument("label image of " + std::to_string(labels.width_px) + "x" +
                                std::to_string(labels.height_px) + " px holds " + std::to_string(labels.ids.size()) +
                                " ids, cannot write " + file.string());
  }
  // cv::Mat wants a mutable pointer; imencode only reads through it.
  const cv::Mat image(labels.height_px, labels.width_px, CV_16UC1, const_cast<std::uint16_t*>(labels.ids.data()));
  std::vector<unsigned char> png;
  bool encoded = false;
  try {
    encoded = cv::imencode(".png", image, png, {cv::IMWRITE_PNG_COMPRESSION, kPngCompressionLevel});
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot encode " + file.string() + ": " + e.what());
  }
  if (!encoded) throw std::runtime_error("cannot encode " + file.string() + " as PNG");
  write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

LabelImage read_label_png(const fs::path& file) {
  const std::vector<unsigned char> bytes = read_all(file);
  check_header(file, bytes);
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) fail(file, "corrupt or truncated PNG data");
  // A grayscale PNG with a transparency chunk decodes with alpha: still not a label image.
  if (image.type() != CV_16UC1) {
    fail(file, "PNG decodes to " + std::to_string(image.channels()) +
                   " channels, expected a 16-bit single-channel label image");
  }
  LabelImage labels(image.cols, image.rows);
  for (int v = 0; v < image.rows; ++v) {
    const auto* row = image.ptr<std::uint16_t>(v);
    std::copy(row, row + image.cols, labels.ids.begin() + static_cast<std::ptrdiff_t>(v) * image.cols);
  }
  return labels;
}

}  // namespace radar4d::infer
