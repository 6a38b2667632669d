#include "infer/io/png_codec.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <system_error>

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
constexpr int kPngRgb = 2;

// What a reader expects, for its messages.
struct Expected {
  int bit_depth;
  int color_type;
  int cv_type;
  const char* kind;       // "16-bit single-channel"
  const char* long_kind;  // "16-bit single-channel (grayscale)"
  std::string_view what;  // "label image"

  // "a 16-bit ...", "an 8-bit ...".
  std::string with_article(const std::string& text) const { return (text.front() == '8' ? "an " : "a ") + text; }
  std::string file_kind() const { return with_article(std::string(kind) + " PNG " + std::string(what)); }
};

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

std::vector<unsigned char> read_all(const fs::path& file, const Expected& expected) {
  std::error_code ec;
  if (!fs::exists(file, ec)) fail(file, "no such file (expected " + expected.file_kind() + ")");
  if (!fs::is_regular_file(file, ec)) fail(file, "not a regular file (expected " + expected.file_kind() + ")");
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
void check_chunks(const fs::path& file, std::span<const unsigned char> bytes) {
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
void check_header(const fs::path& file, const std::vector<unsigned char>& bytes, const Expected& expected) {
  if (bytes.size() < kPngSignature.size() || std::memcmp(bytes.data(), kPngSignature.data(), kPngSignature.size()) != 0) {
    fail(file, "not a PNG file (expected " + expected.file_kind() + ")");
  }
  if (bytes.size() < kIhdrEnd || std::memcmp(bytes.data() + 12, "IHDR", 4) != 0) fail(file, "truncated PNG header");
  const int bit_depth = bytes[kBitDepthAt];
  const int color_type = bytes[kColorTypeAt];
  if (color_type != expected.color_type || bit_depth != expected.bit_depth) {
    fail(file, "PNG is " + std::to_string(bit_depth) + "-bit " + color_type_name(color_type) + ", expected " +
                   expected.with_article(std::string(expected.long_kind) + " " + std::string(expected.what)));
  }
  check_chunks(file, bytes);
}

// The decoded image, of the expected OpenCV type.
cv::Mat read_checked(const fs::path& file, const Expected& expected) {
  const std::vector<unsigned char> bytes = read_all(file, expected);
  check_header(file, bytes, expected);
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty()) fail(file, "corrupt or truncated PNG data");
  // A PNG with a transparency chunk decodes with alpha: still not what was asked for.
  if (image.type() != expected.cv_type) {
    fail(file, "PNG decodes to " + std::to_string(image.channels()) + " channels, expected " +
                   expected.with_article(std::string(expected.kind) + " " + std::string(expected.what)));
  }
  return image;
}

void check_size(const fs::path& file, int width_px, int height_px, size_t values, size_t per_pixel, const char* what) {
  if (width_px <= 0 || height_px <= 0 ||
      values != static_cast<size_t>(width_px) * static_cast<size_t>(height_px) * per_pixel) {
    throw std::invalid_argument(std::string(what) + " of " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                                " px holds " + std::to_string(values) + " values, cannot write " + file.string());
  }
}

void encode_and_write(const fs::path& file, const cv::Mat& image, int compression_level) {
  std::vector<unsigned char> png;
  bool encoded = false;
  try {
    encoded = cv::imencode(".png", image, png, {cv::IMWRITE_PNG_COMPRESSION, compression_level});
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot encode " + file.string() + ": " + e.what());
  }
  if (!encoded) throw std::runtime_error("cannot encode " + file.string() + " as PNG");
  write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace

void write_gray16_png(const fs::path& file, int width_px, int height_px, std::span<const std::uint16_t> samples,
                      int compression_level) {
  check_size(file, width_px, height_px, samples.size(), 1, "image");
  // cv::Mat wants a mutable pointer; imencode only reads through it.
  const cv::Mat image(height_px, width_px, CV_16UC1, const_cast<std::uint16_t*>(samples.data()));
  encode_and_write(file, image, compression_level);
}

void write_gray8_png(const fs::path& file, int width_px, int height_px, std::span<const std::uint8_t> samples,
                     int compression_level) {
  check_size(file, width_px, height_px, samples.size(), 1, "image");
  const cv::Mat image(height_px, width_px, CV_8UC1, const_cast<std::uint8_t*>(samples.data()));
  encode_and_write(file, image, compression_level);
}

Gray16Pixels read_gray16_png(const fs::path& file, std::string_view what) {
  const Expected expected{16, kPngGray, CV_16UC1, "16-bit single-channel", "16-bit single-channel (grayscale)", what};
  const cv::Mat image = read_checked(file, expected);
  Gray16Pixels out;
  out.width_px = image.cols;
  out.height_px = image.rows;
  out.samples.resize(static_cast<size_t>(image.cols) * static_cast<size_t>(image.rows));
  for (int v = 0; v < image.rows; ++v) {
    const auto* row = image.ptr<std::uint16_t>(v);
    std::copy(row, row + image.cols, out.samples.begin() + static_cast<std::ptrdiff_t>(v) * image.cols);
  }
  return out;
}

Gray8Pixels read_gray8_png(const fs::path& file, std::string_view what) {
  const Expected expected{8, kPngGray, CV_8UC1, "8-bit single-channel", "8-bit single-channel (grayscale)", what};
  const cv::Mat image = read_checked(file, expected);
  Gray8Pixels out;
  out.width_px = image.cols;
  out.height_px = image.rows;
  out.samples.resize(static_cast<size_t>(image.cols) * static_cast<size_t>(image.rows));
  for (int v = 0; v < image.rows; ++v) {
    const auto* row = image.ptr<std::uint8_t>(v);
    std::copy(row, row + image.cols, out.samples.begin() + static_cast<std::ptrdiff_t>(v) * image.cols);
  }
  return out;
}

void write_rgb8_png_pixels(const fs::path& file, const Rgb8Image& rgb) {
  check_size(file, rgb.width_px, rgb.height_px, rgb.rgb.size(), 3, "color image");
  // OpenCV stores colour as B, G, R.
  cv::Mat bgr(rgb.height_px, rgb.width_px, CV_8UC3);
  for (int v = 0; v < rgb.height_px; ++v) {
    auto* row = bgr.ptr<std::uint8_t>(v);
    const std::uint8_t* in = rgb.rgb.data() + 3 * static_cast<size_t>(v) * static_cast<size_t>(rgb.width_px);
    for (int u = 0; u < rgb.width_px; ++u) {
      row[3 * u] = in[3 * u + 2];
      row[3 * u + 1] = in[3 * u + 1];
      row[3 * u + 2] = in[3 * u];
    }
  }
  encode_and_write(file, bgr, kPngCompressionDefault);
}

Rgb8Image read_rgb8_png_pixels(const fs::path& file, std::string_view what) {
  const Expected expected{8, kPngRgb, CV_8UC3, "8-bit RGB", "8-bit RGB (3-channel)", what};
  const cv::Mat bgr = read_checked(file, expected);
  Rgb8Image out(bgr.cols, bgr.rows);
  for (int v = 0; v < bgr.rows; ++v) {
    const auto* row = bgr.ptr<std::uint8_t>(v);
    std::uint8_t* dst = out.rgb.data() + 3 * static_cast<size_t>(v) * static_cast<size_t>(bgr.cols);
    for (int u = 0; u < bgr.cols; ++u) {
      dst[3 * u] = row[3 * u + 2];
      dst[3 * u + 1] = row[3 * u + 1];
      dst[3 * u + 2] = row[3 * u];
    }
  }
  return out;
}

void check_png_structure(const fs::path& file, std::span<const unsigned char> bytes) {
  if (bytes.size() < kPngSignature.size() || std::memcmp(bytes.data(), kPngSignature.data(), kPngSignature.size()) != 0) {
    fail(file, "not a PNG file");
  }
  check_chunks(file, bytes);
}

std::vector<unsigned char> read_png_file_checked(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) fail(file, "no such file (expected a PNG image)");
  std::ifstream in(file, std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) fail(file, "cannot read");
  check_png_structure(file, bytes);
  return bytes;
}

}  // namespace radar4d::infer
