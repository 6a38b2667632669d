#include "infer/dataset/npy.hpp"

#include <xtensor/xadapt.hpp>
#include <xtensor/xnpy.hpp>

#include <cctype>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace radar4d::infer {
namespace {

struct NpyHeader {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::size_t> shape;
};

// The header, a Python dict literal as NumPy writes it: {'descr': '<f8', 'fortran_order': False,
// 'shape': (2, 3), } padded with spaces and ended by a newline. Parsed here, strictly, rather
// than by xtensor's xt::detail::parse_header, which indexes past the ends of malformed headers
// (an empty shape value, an empty header: found by tests/fuzz/fuzz_npy). Keys in any order, either
// quote, whitespace anywhere between tokens; each key exactly once; nothing after the dict but
// whitespace. std::runtime_error saying what is wrong.
class NpyHeaderParser {
 public:
  explicit NpyHeaderParser(std::string_view text) : text_(text) {}

  NpyHeader parse() {
    NpyHeader header;
    bool have_descr = false, have_fortran = false, have_shape = false;
    expect('{');
    while (true) {
      skip_space();
      if (peek() == '}') break;
      const std::string key = quoted();
      skip_space();
      expect(':');
      skip_space();
      if (key == "descr" && !have_descr) {
        header.descr = quoted();
        have_descr = true;
      } else if (key == "fortran_order" && !have_fortran) {
        header.fortran_order = boolean();
        have_fortran = true;
      } else if (key == "shape" && !have_shape) {
        header.shape = tuple();
        have_shape = true;
      } else {
        fail((key == "descr" || key == "fortran_order" || key == "shape" ? "repeated key '" : "unknown key '") + key + "'");
      }
      skip_space();
      if (peek() == ',') {
        ++at_;
      } else if (peek() != '}') {
        fail("expected ',' or '}'");
      }
    }
    ++at_;
    skip_space();
    if (at_ != text_.size()) fail("text after the header's dict");
    if (!have_descr || !have_fortran || !have_shape) fail("the header needs 'descr', 'fortran_order' and 'shape'");
    return header;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(what + " (at byte " + std::to_string(at_) + " of the header)");
  }
  char peek() const { return at_ < text_.size() ? text_[at_] : '\0'; }
  void skip_space() {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
  }
  void expect(char c) {
    skip_space();
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++at_;
  }
  std::string quoted() {
    const char quote = peek();
    if (quote != '\'' && quote != '"') fail("expected a quoted string");
    const std::size_t end = text_.find(quote, at_ + 1);
    if (end == std::string_view::npos) fail("unterminated string");
    std::string value(text_.substr(at_ + 1, end - at_ - 1));
    at_ = end + 1;
    return value;
  }
  bool boolean() {
    for (const auto& [word, value] : {std::pair{std::string_view("True"), true}, std::pair{std::string_view("False"), false}}) {
      if (text_.substr(at_, word.size()) == word) {
        at_ += word.size();
        return value;
      }
    }
    fail("expected True or False");
  }
  std::vector<std::size_t> tuple() {
    expect('(');
    std::vector<std::size_t> values;
    while (true) {
      skip_space();
      if (peek() == ')') break;
      values.push_back(integer());
      skip_space();
      if (peek() == ',') {
        ++at_;
      } else if (peek() != ')') {
        fail("expected ',' or ')' in the shape");
      }
    }
    ++at_;
    return values;
  }
  std::size_t integer() {
    if (!std::isdigit(static_cast<unsigned char>(peek()))) fail("expected a dimension");
    std::size_t value = 0;
    while (std::isdigit(static_cast<unsigned char>(peek()))) {
      const std::size_t digit = static_cast<std::size_t>(peek() - '0');
      if (value > (std::numeric_limits<std::size_t>::max() - digit) / 10) fail("dimension too large");
      value = value * 10 + digit;
      ++at_;
    }
    if (peek() == 'L') ++at_;  // Python 2's NumPy wrote long integers so
    return value;
  }

  std::string_view text_;
  std::size_t at_ = 0;
};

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
  NpyHeader header;
  try {
    header = NpyHeaderParser(std::string_view(bytes).substr(header_begin, header_length)).parse();
  } catch (const std::runtime_error& e) {
    throw InputError(name, 0, std::string("bad .npy header: ") + e.what());
  }
  const std::string& descr = header.descr;
  const bool fortran_order = header.fortran_order;
  std::vector<std::size_t>& shape = header.shape;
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
