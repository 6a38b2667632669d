#include "infer/dataset/npy.hpp"

#include <xtensor/xadapt.hpp>
#include <xtensor/xnpy.hpp>

#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace radar4d::infer {
namespace {

template <typename T>
void write_any(const std::filesystem::path& file, const std::vector<std::size_t>& shape, const std::vector<T>& values) {
  std::size_t n = 1;
  for (std::size_t d : shape) n *= d;
  if (n != values.size()) {
    throw std::invalid_argument("write_npy: shape holds " + std::to_string(n) + " values, given " +
                                std::to_string(values.size()));
  }
  const auto view = xt::adapt(values.data(), values.size(), xt::no_ownership(), shape);
  write_file_atomically(file, xt::dump_npy(view));
}

template <typename T>
NpyArray<T> read_any(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(name, 0, "no such file");
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    if (!in) throw InputError(name, 0, "cannot read");
    bytes = s.str();
  }
  // Magic, version, header length (2 bytes in version 1.0, 4 in 2.0), header, data.
  if (bytes.size() < 10 || std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0) {
    throw InputError(name, 0, "not an .npy file (no \\x93NUMPY magic)");
  }
  const auto major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_begin = 0, header_length = 0;
  if (major == 1) {
    header_length = static_cast<unsigned char>(bytes[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    header_begin = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw InputError(name, 0, "truncated .npy header");
    for (int i = 0; i < 4; ++i) header_length |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    header_begin = 12;
  } else {
    throw InputError(name, 0, "unsupported .npy version " + std::to_string(major));
  }
  if (header_begin + header_length > bytes.size()) throw InputError(name, 0, "truncated .npy header");
  std::string descr;
  bool fortran_order = false;
  std::vector<std::size_t> shape;
  try {
    xt::detail::parse_header(bytes.substr(header_begin, header_length), descr, &fortran_order, shape);
  } catch (const std::exception& e) {
    throw InputError(name, 0, std::string("bad .npy header: ") + e.what());
  }
  const std::string expected = xt::detail::build_typestring<T>();
  if (descr != expected) throw InputError(name, 0, "dtype is '" + descr + "', expected '" + expected + "'");
  if (fortran_order) throw InputError(name, 0, "Fortran order; expected C order");
  std::size_t n = 1;
  for (std::size_t d : shape) {
    if (d != 0 && n > std::numeric_limits<std::size_t>::max() / sizeof(T) / d) throw InputError(name, 0, "impossible shape");
    n *= d;
  }
  const std::size_t data_bytes = bytes.size() - header_begin - header_length;
  if (data_bytes != n * sizeof(T)) {
    throw InputError(name, 0, "the header's shape needs " + std::to_string(n * sizeof(T)) + " bytes of data, the file has " +
                                  std::to_string(data_bytes));
  }
  NpyArray<T> out;
  out.shape = std::move(shape);
  out.values.resize(n);
  if (n > 0) std::memcpy(out.values.data(), bytes.data() + header_begin + header_length, n * sizeof(T));
  return out;
}

}  // namespace

void write_npy(const std::filesystem::path& file, const std::vector<std::size_t>& shape, const std::vector<double>& values) {
  write_any(file, shape, values);
}
void write_npy(const std::filesystem::path& file, const std::vector<std::size_t>& shape, const std::vector<float>& values) {
  write_any(file, shape, values);
}
NpyArray<double> read_npy_f8(const std::filesystem::path& file) { return read_any<double>(file); }
NpyArray<float> read_npy_f4(const std::filesystem::path& file) { return read_any<float>(file); }

}  // namespace radar4d::infer
