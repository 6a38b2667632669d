#include "infer/io/png_stored.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace radar4d::infer {
namespace {

// CRC-32 of PNG chunks (ISO 3309, polynomial 0xEDB88320), table-driven.
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0xFFFFFFFFu) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  for (std::uint8_t b : bytes) crc = table[(crc ^ b) & 0xFFu] ^ (crc >> 8);
  return crc;
}

void put_be32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

void put_chunk(std::vector<std::uint8_t>& out, const char (&type)[5], std::span<const std::uint8_t> data) {
  put_be32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t type_at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  put_be32(out, crc32(std::span<const std::uint8_t>(out).subspan(type_at)) ^ 0xFFFFFFFFu);
}

}  // namespace

std::vector<std::uint8_t> encode_png_stored(int width_px, int height_px, int channels,
                                            std::span<const std::uint8_t> samples) {
  if (channels != 1 && channels != 3) throw std::invalid_argument("encode_png_stored: channels must be 1 or 3");
  const std::size_t row_bytes = static_cast<std::size_t>(width_px) * static_cast<std::size_t>(channels);
  if (width_px <= 0 || height_px <= 0 || samples.size() != row_bytes * static_cast<std::size_t>(height_px)) {
    throw std::invalid_argument("encode_png_stored: " + std::to_string(samples.size()) + " samples for a " +
                                std::to_string(width_px) + "x" + std::to_string(height_px) + "x" +
                                std::to_string(channels) + " image");
  }
  // The filtered scanlines: filter type 0 (none) before each row.
  std::vector<std::uint8_t> raw;
  raw.reserve((row_bytes + 1) * static_cast<std::size_t>(height_px));
  for (int r = 0; r < height_px; ++r) {
    raw.push_back(0);
    const auto row = samples.subspan(static_cast<std::size_t>(r) * row_bytes, row_bytes);
    raw.insert(raw.end(), row.begin(), row.end());
  }
  // zlib stream (RFC 1950) of stored deflate blocks (RFC 1951 §3.2.4), at most 65535 bytes each.
  std::vector<std::uint8_t> z = {0x78, 0x01};
  std::size_t at = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - at);
    const bool last = at + n == raw.size();
    z.push_back(last ? 1 : 0);
    z.push_back(static_cast<std::uint8_t>(n));
    z.push_back(static_cast<std::uint8_t>(n >> 8));
    z.push_back(static_cast<std::uint8_t>(~n));
    z.push_back(static_cast<std::uint8_t>(~n >> 8));
    z.insert(z.end(), raw.begin() + static_cast<std::ptrdiff_t>(at), raw.begin() + static_cast<std::ptrdiff_t>(at + n));
    at += n;
  } while (at < raw.size());
  std::uint32_t a = 1, b = 0;  // Adler-32 of the uncompressed data
  for (std::uint8_t v : raw) {
    a = (a + v) % 65521u;
    b = (b + a) % 65521u;
  }
  put_be32(z, (b << 16) | a);

  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> header;
  put_be32(header, static_cast<std::uint32_t>(width_px));
  put_be32(header, static_cast<std::uint32_t>(height_px));
  header.insert(header.end(), {8, static_cast<std::uint8_t>(channels == 1 ? 0 : 2), 0, 0, 0});  // depth, colour type, deflate, filter, no interlace
  put_chunk(png, "IHDR", header);
  put_chunk(png, "IDAT", z);
  put_chunk(png, "IEND", {});
  return png;
}

}  // namespace radar4d::infer
