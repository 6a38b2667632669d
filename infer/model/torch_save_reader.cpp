#include "infer/model/torch_save_reader.hpp"

#include <caffe2/serialize/inline_container.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cstring>
#include <fstream>
#include <map>
#include <system_error>
#include <unordered_map>
#include <vector>

#include "core/error.hpp"

namespace radar4d::infer {

namespace fs = std::filesystem;
using Kind = PickleValue::Kind;

// For messages: "an int", "a numpy.core.multiarray.scalar object".
std::string describe(const PickleValue& value) {
  switch (value.kind) {
    case Kind::kNone: return "None";
    case Kind::kBool: return "a bool";
    case Kind::kInt: return "an int";
    case Kind::kFloat: return "a float";
    case Kind::kString: return "a string";
    case Kind::kBytes: return "a bytes object";
    case Kind::kTuple: return "a tuple";
    case Kind::kList: return "a list";
    case Kind::kDict: return "a dict";
    case Kind::kGlobal: return "the class " + value.text;
    case Kind::kTensor: return "a tensor";
    case Kind::kOpaque: return "a " + value.text + " object";
  }
  return "a value";
}

// The value under a string key of a dict, or nullptr.
PickleRef dict_get(const PickleValue& dict, std::string_view key) {
  for (const auto& [k, v] : dict.entries) {
    if (k->kind == Kind::kString && k->text == key) return v;
  }
  return nullptr;
}

namespace {

// CRC-32 (IEEE 802.3, the zip format's). PyTorch builds its zip reader (miniz) with
// MINIZ_DISABLE_ZIP_READER_CRC32_CHECKS and exports no CRC function, and the infer-only build
// links nothing but LibTorch, so the 256-entry table is made here, at compile time.
constexpr std::array<std::uint32_t, 256> kCrcTable = [] {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}();
static_assert(kCrcTable[1] == 0x77073096u);

std::uint32_t crc32_of(const void* data, std::size_t size) {
  std::uint32_t c = 0xFFFFFFFFu;
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) c = kCrcTable[(c ^ bytes[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::uint64_t little(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// Each record's CRC-32 from the zip's central directory, by its name without the archive's top
// folder ("data.pkl", "data/0"): what PyTorchStreamReader calls the records.
std::map<std::string, std::uint32_t> record_crcs(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  in.seekg(0, std::ios::end);
  const auto file_size = static_cast<std::uint64_t>(in.tellg());
  // The end-of-central-directory record: 22 bytes and a comment of up to 65,535.
  const std::uint64_t tail_size = std::min<std::uint64_t>(file_size, 22 + 65535 + 20);
  std::vector<unsigned char> tail(tail_size);
  in.seekg(static_cast<std::streamoff>(file_size - tail_size));
  in.read(reinterpret_cast<char*>(tail.data()), static_cast<std::streamsize>(tail_size));
  if (!in || tail_size < 22) throw PickleError("the zip ends early");
  std::size_t eocd = tail_size - 22 + 1;
  do {
    --eocd;
    if (little(&tail[eocd], 4) == 0x06054b50u) break;
  } while (eocd > 0);
  if (little(&tail[eocd], 4) != 0x06054b50u) throw PickleError("the zip has no end of central directory");
  std::uint64_t directory_size = little(&tail[eocd + 12], 4);
  std::uint64_t directory_offset = little(&tail[eocd + 16], 4);
  if (directory_offset == 0xFFFFFFFFu || directory_size == 0xFFFFFFFFu) {
    // Zip64: the locator just before the record points at the zip64 end of central directory.
    if (eocd < 20 || little(&tail[eocd - 20], 4) != 0x07064b50u) throw PickleError("the zip64 locator is missing");
    const std::uint64_t zip64_offset = little(&tail[eocd - 20 + 8], 8);
    unsigned char record[56];
    in.seekg(static_cast<std::streamoff>(zip64_offset));
    in.read(reinterpret_cast<char*>(record), sizeof record);
    if (!in || little(record, 4) != 0x06064b50u) throw PickleError("the zip64 end of central directory is missing");
    directory_size = little(record + 40, 8);
    directory_offset = little(record + 48, 8);
  }
  if (directory_offset > file_size || directory_size > file_size - directory_offset) {
    throw PickleError("the zip's central directory lies outside the file");
  }
  std::vector<unsigned char> directory(directory_size);
  in.seekg(static_cast<std::streamoff>(directory_offset));
  in.read(reinterpret_cast<char*>(directory.data()), static_cast<std::streamsize>(directory_size));
  if (!in) throw PickleError("the zip's central directory is cut short");
  std::map<std::string, std::uint32_t> crcs;
  for (std::size_t at = 0; at + 46 <= directory.size();) {
    if (little(&directory[at], 4) != 0x02014b50u) throw PickleError("the zip's central directory is damaged");
    const auto crc = static_cast<std::uint32_t>(little(&directory[at + 16], 4));
    const std::size_t name_length = little(&directory[at + 28], 2);
    const std::size_t extra_length = little(&directory[at + 30], 2);
    const std::size_t comment_length = little(&directory[at + 32], 2);
    if (at + 46 + name_length > directory.size()) throw PickleError("the zip's central directory is damaged");
    const std::string name(reinterpret_cast<const char*>(&directory[at + 46]), name_length);
    const std::size_t slash = name.find('/');
    crcs[slash == std::string::npos ? name : name.substr(slash + 1)] = crc;
    at += 46 + name_length + extra_length + comment_length;
  }
  return crcs;
}

PickleRef make_value(Kind kind, std::string text = {}) {
  auto value = std::make_shared<PickleValue>();
  value->kind = kind;
  value->text = std::move(text);
  return value;
}

PickleRef make_int(std::int64_t n, Kind kind = Kind::kInt) {
  PickleRef value = make_value(kind);
  value->integer = n;
  return value;
}

PickleRef make_tensor(torch::Tensor tensor) {
  PickleRef value = make_value(Kind::kTensor);
  value->tensor = std::move(tensor);
  return value;
}



c10::ScalarType storage_scalar_type(const std::string& storage_class) {
  static const std::map<std::string, c10::ScalarType, std::less<>> types = {
      {"torch.FloatStorage", torch::kFloat32}, {"torch.DoubleStorage", torch::kFloat64},
      {"torch.HalfStorage", torch::kFloat16},  {"torch.BFloat16Storage", torch::kBFloat16},
      {"torch.LongStorage", torch::kInt64},    {"torch.IntStorage", torch::kInt32},
      {"torch.ShortStorage", torch::kInt16},   {"torch.CharStorage", torch::kInt8},
      {"torch.ByteStorage", torch::kUInt8},    {"torch.BoolStorage", torch::kBool}};
  const auto it = types.find(storage_class);
  if (it == types.end()) throw PickleError("unsupported tensor storage " + storage_class);
  return it->second;
}

static_assert(std::endian::native == std::endian::little, "torch.save's pickles and storages are little-endian");

class TorchSaveReader {
 public:
  explicit TorchSaveReader(const std::string& file) : archive_(file), crcs_(record_crcs(file)) {}

  PickleRef read() {
    if (archive_.hasRecord("byteorder")) {
      const auto [data, size] = archive_.getRecord("byteorder");
      check_crc("byteorder", data.get(), size);
      if (std::string_view(static_cast<const char*>(data.get()), size) != "little") {
        throw PickleError("big-endian files are not supported");
      }
    }
    if (!archive_.hasRecord("data.pkl")) throw PickleError("the zip has no data.pkl record");
    const auto [data, size] = archive_.getRecord("data.pkl");
    check_crc("data.pkl", data.get(), size);
    pickle_.assign(static_cast<const char*>(data.get()), size);
    return run();
  }

 private:
  void check_crc(const std::string& record, const void* data, std::size_t size) const {
    const auto it = crcs_.find(record);
    if (it == crcs_.end()) throw PickleError("record " + record + " is not in the zip's central directory");
    if (crc32_of(data, size) != it->second) {
      throw PickleError("record " + record + " is corrupt: its CRC-32 does not match the zip's");
    }
  }

  std::string_view take(std::size_t n) {
    if (n > pickle_.size() - pos_) throw PickleError("the pickle ends early");
    const std::string_view bytes(pickle_.data() + pos_, n);
    pos_ += n;
    return bytes;
  }
  template <typename T>
  T little_endian() {
    T value;
    std::memcpy(&value, take(sizeof(T)).data(), sizeof(T));
    return value;
  }
  std::string line() {
    const std::size_t end = pickle_.find('\n', pos_);
    if (end == std::string::npos) throw PickleError("the pickle ends early");
    std::string text = pickle_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return text;
  }
  static std::int64_t parse_int(std::string text) {
    if (!text.empty() && text.back() == 'L') text.pop_back();  // protocol 0 longs
    std::int64_t value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size()) throw PickleError("bad integer '" + text + "'");
    return value;
  }
  // LONG1/LONG4: little-endian two's complement; wider than 64 bits becomes opaque.
  PickleRef long_integer(std::size_t bytes) {
    const std::string_view data = take(bytes);
    if (bytes > 8) return make_value(Kind::kOpaque, "large integer");
    std::uint64_t value = 0;
    for (std::size_t i = 0; i < bytes; ++i) value |= std::uint64_t(static_cast<unsigned char>(data[i])) << (8 * i);
    if (bytes > 0 && bytes < 8 && (static_cast<unsigned char>(data[bytes - 1]) & 0x80))
      value |= ~std::uint64_t{0} << (8 * bytes);
    return make_int(static_cast<std::int64_t>(value));
  }

  void push(PickleRef value) { stack_.push_back(std::move(value)); }
  PickleRef pop() {
    if (stack_.empty() || (!marks_.empty() && stack_.size() <= marks_.back())) throw PickleError("malformed pickle");
    PickleRef value = std::move(stack_.back());
    stack_.pop_back();
    return value;
  }
  PickleValue& top(Kind kind) {
    if (stack_.empty() || stack_.back()->kind != kind) throw PickleError("malformed pickle");
    return *stack_.back();
  }
  std::vector<PickleRef> pop_mark() {
    if (marks_.empty()) throw PickleError("malformed pickle (no mark)");
    std::vector<PickleRef> items(stack_.begin() + static_cast<std::ptrdiff_t>(marks_.back()), stack_.end());
    stack_.resize(marks_.back());
    marks_.pop_back();
    return items;
  }
  PickleRef sequence(Kind kind, std::vector<PickleRef> items) {
    PickleRef value = make_value(kind);
    value->items = std::move(items);
    return value;
  }
  void add_entries(PickleValue& dict, const std::vector<PickleRef>& flat) {
    if (flat.size() % 2 != 0) throw PickleError("malformed pickle (odd dict items)");
    for (std::size_t i = 0; i < flat.size(); i += 2) dict.entries.emplace_back(flat[i], flat[i + 1]);
  }
  void memoize(std::int64_t index) {
    if (stack_.empty()) throw PickleError("malformed pickle");
    memo_[index] = stack_.back();
  }
  PickleRef recall(std::int64_t index) {
    const auto it = memo_.find(index);
    if (it == memo_.end()) throw PickleError("malformed pickle (unknown memo " + std::to_string(index) + ")");
    return it->second;
  }
  PickleRef text_value(Kind kind, std::size_t length) { return make_value(kind, std::string(take(length))); }

  PickleRef run() {
    for (;;) {
      const auto op = static_cast<unsigned char>(take(1)[0]);
      switch (op) {
        case 0x80: take(1); break;  // PROTO
        case 0x95: take(8); break;  // FRAME
        case '.': return pop();     // STOP
        case '(': marks_.push_back(stack_.size()); break;
        case '0': pop(); break;
        case '1': pop_mark(); break;
        case '2': {
          PickleRef value = pop();
          push(value);
          push(value);
          break;
        }
        case 'N': push(make_value(Kind::kNone)); break;
        case 0x88: push(make_int(1, Kind::kBool)); break;
        case 0x89: push(make_int(0, Kind::kBool)); break;
        case 'J': push(make_int(little_endian<std::int32_t>())); break;
        case 'K': push(make_int(little_endian<std::uint8_t>())); break;
        case 'M': push(make_int(little_endian<std::uint16_t>())); break;
        case 0x8a: push(long_integer(little_endian<std::uint8_t>())); break;
        case 0x8b: push(long_integer(little_endian<std::uint32_t>())); break;
        case 'I': {
          const std::string text = line();
          push(text == "01" || text == "00" ? make_int(text == "01", Kind::kBool) : make_int(parse_int(text)));
          break;
        }
        case 'L': push(make_int(parse_int(line()))); break;
        case 'G': {  // big-endian double
          std::array<char, 8> bytes;
          const std::string_view data = take(8);
          std::reverse_copy(data.begin(), data.end(), bytes.begin());
          PickleRef value = make_value(Kind::kFloat);
          std::memcpy(&value->real, bytes.data(), 8);
          push(value);
          break;
        }
        case 'F': {
          PickleRef value = make_value(Kind::kFloat);
          value->real = std::strtod(line().c_str(), nullptr);
          push(value);
          break;
        }
        case 'X': push(text_value(Kind::kString, little_endian<std::uint32_t>())); break;
        case 0x8c: push(text_value(Kind::kString, little_endian<std::uint8_t>())); break;
        case 0x8d: push(text_value(Kind::kString, little_endian<std::uint64_t>())); break;
        case 'U': push(text_value(Kind::kString, little_endian<std::uint8_t>())); break;  // Python 2 str
        case 'T': push(text_value(Kind::kString, little_endian<std::uint32_t>())); break;
        case 'C': push(text_value(Kind::kBytes, little_endian<std::uint8_t>())); break;
        case 'B': push(text_value(Kind::kBytes, little_endian<std::uint32_t>())); break;
        case 0x8e: push(text_value(Kind::kBytes, little_endian<std::uint64_t>())); break;
        case ')': push(sequence(Kind::kTuple, {})); break;
        case 't': push(sequence(Kind::kTuple, pop_mark())); break;
        case 0x85:
        case 0x86:
        case 0x87: {
          std::vector<PickleRef> items(op - 0x84);
          for (auto it = items.rbegin(); it != items.rend(); ++it) *it = pop();
          push(sequence(Kind::kTuple, std::move(items)));
          break;
        }
        case ']':
        case 0x8f: push(sequence(Kind::kList, {})); break;  // EMPTY_LIST, EMPTY_SET (kept as lists)
        case 'l':
        case 0x91: push(sequence(Kind::kList, pop_mark())); break;  // LIST, FROZENSET
        case 'a': {
          PickleRef value = pop();
          top(Kind::kList).items.push_back(std::move(value));
          break;
        }
        case 'e':
        case 0x90: {  // APPENDS, ADDITEMS
          std::vector<PickleRef> values = pop_mark();
          auto& list = top(Kind::kList).items;
          list.insert(list.end(), values.begin(), values.end());
          break;
        }
        case '}': push(make_value(Kind::kDict)); break;
        case 'd': {
          PickleRef dict = make_value(Kind::kDict);
          add_entries(*dict, pop_mark());
          push(dict);
          break;
        }
        case 's': {
          PickleRef value = pop();
          PickleRef key = pop();
          top(Kind::kDict).entries.emplace_back(std::move(key), std::move(value));
          break;
        }
        case 'u': {
          const std::vector<PickleRef> flat = pop_mark();
          add_entries(top(Kind::kDict), flat);
          break;
        }
        case 'c': {
          std::string module = line();
          push(make_value(Kind::kGlobal, module + "." + line()));
          break;
        }
        case 0x93: {  // STACK_GLOBAL
          PickleRef name = pop();
          PickleRef module = pop();
          if (name->kind != Kind::kString || module->kind != Kind::kString) throw PickleError("malformed pickle");
          push(make_value(Kind::kGlobal, module->text + "." + name->text));
          break;
        }
        case 'R': {
          PickleRef args = pop();
          PickleRef callable = pop();
          push(reduce(*callable, *args));
          break;
        }
        case 'b': pop(); break;  // BUILD: an object's attributes (a state_dict's _metadata) are not needed
        case 0x81:               // NEWOBJ
        case 0x92: {             // NEWOBJ_EX
          if (op == 0x92) pop();
          pop();
          PickleRef cls = pop();
          push(make_value(Kind::kOpaque, cls->text));
          break;
        }
        case 'q': memoize(little_endian<std::uint8_t>()); break;
        case 'r': memoize(little_endian<std::uint32_t>()); break;
        case 0x94: memoize(static_cast<std::int64_t>(memo_.size())); break;
        case 'p': memoize(parse_int(line())); break;
        case 'h': push(recall(little_endian<std::uint8_t>())); break;
        case 'j': push(recall(little_endian<std::uint32_t>())); break;
        case 'g': push(recall(parse_int(line()))); break;
        case 'Q': {
          PickleRef id = pop();
          push(storage(*id));
          break;
        }
        default: {
          char hex[8];
          std::snprintf(hex, sizeof hex, "0x%02x", op);
          throw PickleError(std::string("unsupported pickle opcode ") + hex);
        }
      }
    }
  }

  PickleRef reduce(const PickleValue& callable, const PickleValue& args) {
    if (callable.kind != Kind::kGlobal || args.kind != Kind::kTuple) throw PickleError("malformed pickle (reduce)");
    const std::string& name = callable.text;
    if (name == "collections.OrderedDict") return make_value(Kind::kDict);  // its items follow
    if (name == "torch._utils._rebuild_tensor_v2" || name == "torch._utils._rebuild_tensor")
      return rebuild_tensor(args);
    // A torch.nn.Parameter (state_dict(keep_vars=True)) and the C++ pickler's typed containers
    // wrap their value as the first argument.
    const bool wrapper = name == "torch._utils._rebuild_parameter" ||
                         name == "torch._utils._rebuild_parameter_with_state" ||
                         name == "torch.jit._pickle.restore_type_tag" || name.starts_with("torch.jit._pickle.build_");
    if (wrapper && !args.items.empty()) return args.items.front();
    return make_value(Kind::kOpaque, name);
  }

  static std::vector<std::int64_t> int_tuple(const PickleValue& value) {
    if (value.kind != Kind::kTuple) throw PickleError("malformed tensor (size or stride)");
    std::vector<std::int64_t> ints;
    for (const PickleRef& item : value.items) {
      if (item->kind != Kind::kInt || item->integer < 0) throw PickleError("malformed tensor (size or stride)");
      ints.push_back(item->integer);
    }
    return ints;
  }

  // _rebuild_tensor_v2(storage, offset, size, stride, requires_grad, backward_hooks[, metadata])
  static PickleRef rebuild_tensor(const PickleValue& args) {
    if (args.items.size() < 4 || args.items[0]->kind != Kind::kTensor || args.items[1]->kind != Kind::kInt) {
      throw PickleError("malformed tensor");
    }
    const torch::Tensor& storage = args.items[0]->tensor;
    const std::int64_t offset = args.items[1]->integer;
    const std::vector<std::int64_t> size = int_tuple(*args.items[2]), stride = int_tuple(*args.items[3]);
    if (size.size() != stride.size() || offset < 0) throw PickleError("malformed tensor");
    // Every element must lie inside the storage.
    constexpr std::int64_t kMaxElements = std::int64_t{1} << 40;
    std::int64_t elements = 1, last = offset;
    for (std::size_t d = 0; d < size.size(); ++d) {
      if (size[d] == 0) elements = 0;
      if (size[d] > kMaxElements || stride[d] > kMaxElements) throw PickleError("malformed tensor (too large)");
      elements = std::min(elements * size[d], kMaxElements);
      if (size[d] > 0) last += (size[d] - 1) * stride[d];
    }
    if (elements >= kMaxElements || (elements > 0 && last >= storage.numel())) {
      throw PickleError("a tensor reaches past the end of its storage");
    }
    return make_tensor(storage.as_strided(size, stride, offset));
  }

  // A storage's persistent id: ("storage", storage class, record key, device, elements). The
  // device is ignored: everything lands on the CPU.
  PickleRef storage(const PickleValue& id) {
    if (id.kind != Kind::kTuple || id.items.size() < 5 || id.items[0]->kind != Kind::kString ||
        id.items[0]->text != "storage" || id.items[1]->kind != Kind::kGlobal || id.items[2]->kind != Kind::kString ||
        id.items[4]->kind != Kind::kInt || id.items[4]->integer < 0) {
      throw PickleError("unsupported persistent id in the pickle");
    }
    const std::string& key = id.items[2]->text;
    if (const auto it = storages_.find(key); it != storages_.end()) return make_tensor(it->second);
    const c10::ScalarType type = storage_scalar_type(id.items[1]->text);
    const std::int64_t elements = id.items[4]->integer;
    const auto element_size = static_cast<std::int64_t>(c10::elementSize(type));
    torch::Tensor tensor;
    if (elements == 0) {
      tensor = torch::empty({0}, torch::TensorOptions().dtype(type));
    } else {
      const std::string record = "data/" + key;
      if (!archive_.hasRecord(record)) throw PickleError("the zip has no record " + record);
      const auto [data, bytes] = archive_.getRecord(record);
      check_crc(record, data.get(), bytes);
      if (static_cast<std::int64_t>(bytes) / element_size != elements ||
          static_cast<std::int64_t>(bytes) % element_size != 0) {
        throw PickleError("record " + record + " holds " + std::to_string(bytes) + " bytes, not " +
                          std::to_string(elements) + " elements of " + c10::toString(type));
      }
      tensor = torch::empty({elements}, torch::TensorOptions().dtype(type));
      std::memcpy(tensor.data_ptr(), data.get(), bytes);
    }
    storages_.emplace(key, tensor);
    return make_tensor(tensor);
  }

  caffe2::serialize::PyTorchStreamReader archive_;
  std::map<std::string, std::uint32_t> crcs_;  // by record name
  std::string pickle_;
  std::size_t pos_ = 0;
  std::vector<PickleRef> stack_;
  std::vector<std::size_t> marks_;
  std::unordered_map<std::int64_t, PickleRef> memo_;
  std::map<std::string, torch::Tensor> storages_;  // by record key: tensors may share one
};

// The first line of a message (c10::Error appends a C++ backtrace).
std::string first_line(const std::string& message) { return message.substr(0, message.find('\n')); }

// What torch.save (or torch::pickle_save) wrote to `file`.
}  // namespace

PickleRef read_torch_save(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(file.string(), 0, "no such file");
  if (!fs::is_regular_file(file, ec)) throw InputError(file.string(), 0, "not a regular file");
  if (fs::file_size(file, ec) == 0) throw InputError(file.string(), 0, "the file is empty");
  const std::string not_torch_save = "cannot read it as a file written by torch.save";
  {
    // torch.save(..., _use_new_zipfile_serialization=False) writes a bare pickle, not a zip.
    std::ifstream in(file, std::ios::binary);
    char head[2] = {};
    in.read(head, 2);
    if (head[0] == '\x80' && head[1] == '\x02') {
      throw InputError(file.string(), 0,
                       not_torch_save +
                           " in its zip format: it is in the legacy format "
                           "(_use_new_zipfile_serialization=False); save it again with torch.save's default");
    }
  }
  try {
    return TorchSaveReader(file.string()).read();
  } catch (const PickleError& e) {
    throw InputError(file.string(), 0, not_torch_save + ": " + e.what());
  } catch (const c10::Error& e) {
    throw InputError(file.string(), 0,
                     not_torch_save + " (in its default zip format); it may be truncated or of another kind (" +
                         first_line(e.what_without_backtrace()) + ")");
  } catch (const std::exception& e) {
    throw InputError(file.string(), 0, not_torch_save + " (" + first_line(e.what()) + ")");
  }
}


}  // namespace radar4d::infer
