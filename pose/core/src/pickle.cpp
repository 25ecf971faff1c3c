// A bounded unpickler: see pickle.h for why it is hand-written and what it reads.
#include "imuposer/core/pickle.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <unordered_map>

#include "imuposer/core/error.h"
#include "imuposer/core/printable_text.h"
#include "imuposer/core/text_file.h"
#include "imuposer/core/zip_reader.h"

namespace imuposer {
namespace {

__extension__ using Int128 = __int128;  // GCC/Clang's 128-bit integer (__extension__: no -Wpedantic)

using Kind = PickleValue::Kind;
// Values cost ~200 bytes each (2^20: ~200 MB at most); container items 4 (2^24: 64 MB).
constexpr std::size_t kMaxStack = 1u << 20, kMaxMemo = 1u << 20, kMaxValues = 1u << 20, kMaxItems = 1u << 24;
constexpr std::int64_t kMaxDenseElements = 1 << 24;  // 128 MB of doubles; SMPL-X J_regressor is 0.6M
constexpr std::uint64_t kMaxBroadcastBytes = std::uint64_t{16} << 20;  // a stride-0 tensor, as doubles

// A Python 2 str's bytes read as Latin-1, as UTF-8.
std::string latin1_to_utf8(const std::string& s) {
  std::string out;
  for (const unsigned char c : s) {
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

// What an allow-listed global stands for.
enum class Global {
  reconstruct,
  ndarray,
  dtype,
  scalar,
  codecs_encode,
  reconstructor,
  object,
  csc,
  csr,
  chumpy,
  ordered_dict,
  set,
  bytes,
  frombuffer,
  rebuild_tensor,
  load_from_bytes,
  storage_f32,
  storage_f64,
  storage_i64,
  storage_i32,
  storage_u8
};

bool lookup_global(const std::string& module, const std::string& name, Global& out) {
  const std::string g = module + "." + name;
  struct Entry {
    const char* name;
    Global global;
  };
  static const Entry entries[] = {
      {"numpy.core.multiarray._reconstruct", Global::reconstruct},
      {"numpy._core.multiarray._reconstruct", Global::reconstruct},
      {"numpy.core.numeric._frombuffer", Global::frombuffer},  // protocol 5 arrays
      {"numpy._core.numeric._frombuffer", Global::frombuffer},
      {"numpy.ndarray", Global::ndarray},
      {"numpy.dtype", Global::dtype},
      {"numpy.core.multiarray.scalar", Global::scalar},
      {"numpy._core.multiarray.scalar", Global::scalar},
      {"_codecs.encode", Global::codecs_encode},
      {"copy_reg._reconstructor", Global::reconstructor},
      {"copyreg._reconstructor", Global::reconstructor},
      {"__builtin__.object", Global::object},
      {"builtins.object", Global::object},
      {"scipy.sparse.csc.csc_matrix", Global::csc},
      {"scipy.sparse._csc.csc_matrix", Global::csc},
      {"scipy.sparse.csr.csr_matrix", Global::csr},
      {"scipy.sparse._csr.csr_matrix", Global::csr},
      {"chumpy.ch.Ch", Global::chumpy},
      {"collections.OrderedDict", Global::ordered_dict},
      {"__builtin__.set", Global::set},  // chumpy's state holds sets (read as lists)
      {"builtins.set", Global::set},
      {"__builtin__.bytes", Global::bytes},  // bytes() at protocol 2: b''
      {"builtins.bytes", Global::bytes},
      // torch tensors in a plain pickle (pickle.dump of torch tensors, as the IMUPoser dataset is saved):
      // each storage is a legacy torch.save blob, read by load_torch_storage.
      {"torch._utils._rebuild_tensor_v2", Global::rebuild_tensor},
      {"torch.storage._load_from_bytes", Global::load_from_bytes},
      {"torch.FloatStorage", Global::storage_f32},
      {"torch.DoubleStorage", Global::storage_f64},
      {"torch.LongStorage", Global::storage_i64},
      {"torch.IntStorage", Global::storage_i32},
      {"torch.ByteStorage", Global::storage_u8},
      {"torch.BoolStorage", Global::storage_u8},
  };
  for (const Entry& e : entries)
    if (g == e.name) {
      out = e.global;
      return true;
    }
  return false;
}

// A numpy dtype descr ("f8", "<i4", …) with its byte order; element sizes 1–8.
struct DtypeInfo {
  char kind = 'f';  // f, i, u, b
  int size = 8;
  bool big_endian = false;
};

// One file's memory bound, shared by its pickle and every storage blob inside it: array and storage
// bytes (numpy arrays, tensors widened to doubles, zip members, legacy blobs), every string and bytes value a
// nested blob or a REDUCE makes, and container items added (BUILD can copy a dict into itself, doubling
// it each time). A memo GET replays a value without copying; a call replayed from the memo copies again,
// and each copy counts.
struct Budget {
  std::uint64_t limit_bytes = 0, bytes = 0, items = 0;
  static Budget for_file(std::size_t file_bytes) { return {8 * std::uint64_t{file_bytes} + (std::uint64_t{64} << 20)}; }
};

class Machine {
 public:
  Machine(std::span<const std::uint8_t> data, const std::string& what, std::vector<PickleValue>& values,
          Budget& budget, bool torch_blob = false)
      : d_(data), what_(what), values_(values), budget_(budget), torch_blob_(torch_blob) {}

  // Runs one pickle from `start` to its STOP; the root value's id. end() is the byte after STOP.
  std::uint32_t run(std::size_t start = 0);
  std::size_t end() const { return pos_; }
  // Storages a legacy torch.save blob's pickle named by persistent id: key → value id (a 1-D array).
  std::map<std::string, std::uint32_t> storages;
  // torch.save's zip layout: persistent ids name the archive's members PREFIX + "data/" + key, and the
  // arrays may take 8× the whole file (not only data.pkl). `zip` must outlive run().
  void read_storages_from(const ZipReader* zip, std::string prefix) {
    zip_ = zip;
    zip_prefix_ = std::move(prefix);
  }

 private:
  std::span<const std::uint8_t> d_;
  std::size_t pos_ = 0, op_pos_ = 0;
  const std::string& what_;
  std::vector<PickleValue>& values_;
  Budget& budget_;
  bool torch_blob_ = false;
  const ZipReader* zip_ = nullptr;
  std::string zip_prefix_;
  std::string big_integer_;                 // the bytes of the last integer wider than 8 bytes
  std::vector<std::uint32_t> stack_;
  std::vector<std::size_t> marks_;
  std::vector<std::uint32_t> memo_;  // value ids
  std::vector<bool> memo_set_;
  // Globals and dtypes: the value ids that stand for them (kind object, text "module.name").
  std::unordered_map<std::uint32_t, Global> globals_;
  std::unordered_map<std::uint32_t, DtypeInfo> dtypes_;
  // Bytes against the file's one budget (see Budget).
  void spend_array_bytes(std::uint64_t bytes) {
    budget_.bytes += bytes;
    if (budget_.bytes > budget_.limit_bytes)
      fail("its storages, arrays and copies would take more than 8× the file's size plus 64 MiB");
  }
  void add_items(std::size_t n) {
    budget_.items += n;
    if (budget_.items > kMaxItems) fail("more than " + std::to_string(kMaxItems) + " container items");
  }

  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(what_ + ": pickle: " + printable_text(why) + " (at byte " + std::to_string(op_pos_) + ")");
  }
  void need(std::uint64_t n) const {
    if (n > d_.size() - pos_)
      throw InputError(what_ + ": truncated pickle (the opcode at byte " + std::to_string(op_pos_) + " needs " +
                       std::to_string(n) + " bytes, " + std::to_string(d_.size() - pos_) + " left)");
  }
  std::uint64_t uint_le(int n) {
    need(n);
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(d_[pos_ + i]) << (8 * i);
    pos_ += n;
    return v;
  }
  std::string bytes(std::uint64_t n) {
    need(n);
    std::string s(reinterpret_cast<const char*>(d_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  std::string line() {
    const std::size_t start = pos_;
    while (pos_ < d_.size() && d_[pos_] != '\n') ++pos_;
    if (pos_ >= d_.size()) need(1);
    std::string s(reinterpret_cast<const char*>(d_.data() + start), pos_ - start);
    ++pos_;
    return s;
  }

  std::uint32_t make(PickleValue v) {
    if (values_.size() >= kMaxValues) fail("more than " + std::to_string(kMaxValues) + " values");
    values_.push_back(std::move(v));
    return static_cast<std::uint32_t>(values_.size() - 1);
  }
  std::uint32_t make_int(std::int64_t i) {
    PickleValue v;
    v.kind = Kind::integer;
    v.integer = i;
    return make(std::move(v));
  }
  std::uint32_t make_text(std::string s, Kind k, bool latin1 = false) {
    if (torch_blob_) spend_array_bytes(s.size());  // a blob's bytes are a copy, not the file's
    PickleValue v;
    v.kind = k;
    v.text = std::move(s);
    v.latin1 = latin1;
    return make(std::move(v));
  }
  void push(std::uint32_t id) {
    if (stack_.size() >= kMaxStack) fail("stack deeper than " + std::to_string(kMaxStack));
    stack_.push_back(id);
  }
  std::uint32_t pop() {
    if (stack_.empty() || (!marks_.empty() && stack_.size() <= marks_.back())) fail("stack underflow");
    const std::uint32_t id = stack_.back();
    stack_.pop_back();
    return id;
  }
  std::uint32_t top() {
    if (stack_.empty() || (!marks_.empty() && stack_.size() <= marks_.back())) fail("stack underflow");
    return stack_.back();
  }
  // The values above the topmost mark, removing them and the mark.
  std::vector<std::uint32_t> pop_mark() {
    if (marks_.empty()) fail("no mark on the stack");
    const std::size_t m = marks_.back();
    marks_.pop_back();
    std::vector<std::uint32_t> items(stack_.begin() + static_cast<std::ptrdiff_t>(m), stack_.end());
    stack_.resize(m);
    return items;
  }
  // The decimal memo index of a text PUT/GET.
  std::uint64_t memo_index_line() {
    const std::string s = line();
    try {
      std::size_t used = 0;
      const std::uint64_t v = std::stoull(s, &used);
      if (used == s.size()) return v;
    } catch (const std::exception&) {
    }
    fail("bad memo index '" + s.substr(0, 32) + "'");
  }
  void put(std::uint64_t index) {
    if (index >= kMaxMemo) fail("memo index " + std::to_string(index) + " too large");
    if (memo_.size() <= index) {
      memo_.resize(index + 1, 0);
      memo_set_.resize(index + 1, false);
    }
    memo_[index] = top();
    memo_set_[index] = true;
  }
  void get(std::uint64_t index) {
    if (index >= memo_.size() || !memo_set_[index]) fail("memo entry " + std::to_string(index) + " was never stored");
    push(memo_[index]);
  }
  PickleValue& val(std::uint32_t id) { return values_[id]; }

  const Global* global_of(std::uint32_t id) const {
    const auto it = globals_.find(id);
    return it == globals_.end() ? nullptr : &it->second;
  }
  const DtypeInfo* dtype_of(std::uint32_t id) const {
    const auto it = dtypes_.find(id);
    return it == dtypes_.end() ? nullptr : &it->second;
  }
  std::string text(std::uint32_t id) {
    const PickleValue& v = val(id);
    if (v.kind != Kind::text) fail("expected a string");
    return v.latin1 ? latin1_to_utf8(v.text) : v.text;
  }
  // Raw bytes of a bytes value or a Python 2 str.
  std::string raw(std::uint32_t id, const std::string& role) {
    const PickleValue& v = val(id);
    if (v.kind == Kind::bytes || (v.kind == Kind::text && v.latin1)) return v.text;
    if (v.kind == Kind::list) fail(role + " is a list: an object array (not read; save numeric arrays)");
    fail(role + " is not bytes");
  }
  std::int64_t integer(std::uint32_t id, const std::string& role) {
    const PickleValue& v = val(id);
    if (v.kind == Kind::object && v.text == "int") fail(role + " is an integer wider than 64 bits");
    if (v.kind != Kind::integer && v.kind != Kind::boolean) fail(role + " is not an integer");
    return v.integer;
  }
  const std::vector<std::uint32_t>& tuple(std::uint32_t id, const std::string& role) {
    const PickleValue& v = val(id);
    if (v.kind != Kind::tuple && v.kind != Kind::list) fail(role + " is not a tuple");
    return v.items;
  }

  DtypeInfo parse_dtype(const std::string& descr) {
    DtypeInfo t;
    std::string s = descr;
    if (!s.empty() && (s[0] == '<' || s[0] == '>' || s[0] == '|' || s[0] == '=')) {
      t.big_endian = s[0] == '>';
      s = s.substr(1);
    }
    if (s.size() != 2 || (s[0] != 'f' && s[0] != 'i' && s[0] != 'u' && s[0] != 'b') || s[1] < '1' || s[1] > '8')
      fail("unsupported dtype '" + descr + "'" +
           (descr.find('O') != std::string::npos ? " (an object array: save numeric arrays)" : ""));
    t.kind = s[0];
    t.size = s[1] - '0';
    const bool ok = (t.kind == 'f' && (t.size == 4 || t.size == 8)) ||
                    ((t.kind == 'i' || t.kind == 'u') && (t.size == 1 || t.size == 2 || t.size == 4 || t.size == 8)) ||
                    (t.kind == 'b' && t.size == 1);
    if (!ok) fail("unsupported dtype '" + descr + "'");
    return t;
  }

  // Element `i` of raw data as the widest type of its kind.
  static std::uint64_t element_bits(const std::string& data, std::size_t i, const DtypeInfo& t) {
    std::uint64_t v = 0;
    for (int b = 0; b < t.size; ++b) {
      const auto byte = static_cast<std::uint8_t>(data[i * t.size + b]);
      const int shift = t.big_endian ? 8 * (t.size - 1 - b) : 8 * b;
      v |= static_cast<std::uint64_t>(byte) << shift;
    }
    return v;
  }

  // Fills `a` (shape set) from raw element data of dtype `t`, in C or Fortran order.
  void fill_array(NpyArray& a, const std::string& data, const DtypeInfo& t, bool fortran) {
    const std::int64_t n = a.size();
    if (static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(t.size) != data.size())
      fail("array data holds " + std::to_string(data.size()) + " bytes, its shape needs " +
           std::to_string(static_cast<std::uint64_t>(n) * t.size));
    // The stored type: f4/f8 as they are; integers widened to i32/i64/u32/u8 as npy.h knows them.
    DType out;
    if (t.kind == 'f')
      out = t.size == 4 ? DType::f32 : DType::f64;
    else if (t.kind == 'b' || (t.kind == 'u' && t.size == 1))
      out = DType::u8;
    else if (t.kind == 'u' && t.size <= 4)
      out = DType::u32;
    else if (t.size <= 4)
      out = DType::i32;
    else
      out = DType::i64;
    a.dtype = out;
    const std::size_t es = dtype_size(out);
    spend_array_bytes(static_cast<std::uint64_t>(n) * es);
    a.bytes.assign(static_cast<std::size_t>(n) * es, 0);
    // Fortran order: element k of the data is at C index with the axes reversed.
    const std::size_t rank = a.shape.size();
    std::vector<std::int64_t> idx(rank, 0);
    for (std::int64_t k = 0; k < n; ++k) {
      std::size_t c = static_cast<std::size_t>(k);
      if (fortran && rank > 1) {
        c = 0;
        for (std::size_t ax = 0; ax < rank; ++ax) c = c * static_cast<std::size_t>(a.shape[ax]) + idx[ax];
        for (std::size_t ax = 0; ax < rank; ++ax) {  // next Fortran index: the first axis varies fastest
          if (++idx[ax] < a.shape[ax]) break;
          idx[ax] = 0;
        }
      }
      std::uint64_t bits = element_bits(data, static_cast<std::size_t>(k), t);
      if (t.kind == 'i' && t.size < 8 && (bits >> (8 * t.size - 1)) & 1) bits |= ~0ull << (8 * t.size);  // sign
      if (out == DType::i64 && t.kind == 'u' &&
          bits > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
        fail("uint64 value " + std::to_string(bits) + " does not fit int64");
      std::memcpy(a.bytes.data() + c * es, &bits, es);  // little-endian host: the low bytes
    }
  }

  // An array shape: non-negative sizes whose product stays below 2^40 (checked again against the data).
  std::vector<std::int64_t> shape_of(std::uint32_t id) {
    std::vector<std::int64_t> shape;
    std::uint64_t n = 1;
    const std::vector<std::uint32_t>& dims = tuple(id, "the array shape");
    if (dims.size() > kMaxArrayRank) fail("an array of more than " + std::to_string(kMaxArrayRank) + " dimensions");
    for (const std::uint32_t d : dims) {
      const std::int64_t e = integer(d, "an array dimension");
      if (e < 0) fail("negative array dimension");
      if (e > 0 && n > (std::uint64_t{1} << 40) / static_cast<std::uint64_t>(e)) fail("array shape too large");
      n *= static_cast<std::uint64_t>(e);
      shape.push_back(e);
    }
    return shape;
  }

  void build_array(std::uint32_t obj, std::uint32_t state) {
    const std::vector<std::uint32_t> s = tuple(state, "the array state");
    // (version, shape, dtype, is_fortran, data) or, from old numpy, without the version.
    const std::size_t off = s.size() == 5 ? 1 : 0;
    if (s.size() != 4 && s.size() != 5)
      fail("array state has " + std::to_string(s.size()) + " fields (expected 4 or 5)");
    NpyArray a;
    a.shape = shape_of(s[off]);
    const DtypeInfo* t = dtype_of(s[off + 1]);
    if (!t) fail("array state without a dtype");
    const bool fortran = integer(s[off + 2], "the array's Fortran flag") != 0;
    fill_array(a, raw(s[off + 3], "the array data"), *t, fortran);
    val(obj).array = std::move(a);
    val(obj).kind = Kind::array;
  }

  // A legacy torch.save blob of one storage: pickles of the magic number, the protocol version
  // (1001), the system info and the storage (a persistent id), then the list of storage keys, then per
  // key its element count (int64) and raw little-endian elements.
  std::uint32_t load_torch_storage(const std::string& blob) {
    const std::span<const std::uint8_t> b(reinterpret_cast<const std::uint8_t*>(blob.data()), blob.size());
    Machine m(b, what_, values_, budget_, true);
    m.run(0);
    static const std::string magic("\x6c\xfc\x9c\x46\xf9\x20\x6a\xa8\x50\x19", 10);
    if (m.big_integer_ != magic) fail("a torch storage without torch.save's magic number");
    const std::uint32_t version = m.run(m.end());
    if (values_[version].kind != Kind::integer || values_[version].integer != 1001)
      fail("a torch storage of an unknown legacy version");
    m.run(m.end());  // system info
    const std::uint32_t storage = m.run(m.end());
    const std::uint32_t keys = m.run(m.end());
    std::size_t pos = m.end();
    for (const std::uint32_t k : values_[keys].items) {
      const auto it = m.storages.find(values_[k].text);
      if (it == m.storages.end()) fail("a torch storage key without its storage");
      if (pos + 8 > b.size()) fail("a torch storage cut short");
      std::uint64_t count = 0;
      for (int i = 0; i < 8; ++i) count |= static_cast<std::uint64_t>(b[pos + i]) << (8 * i);
      pos += 8;
      PickleValue& st = values_[it->second];
      const std::size_t es = dtype_size(st.array.dtype);
      if (count != static_cast<std::uint64_t>(st.array.shape[0]) || count > (b.size() - pos) / es)
        fail("a torch storage whose data does not match its size");
      st.array.bytes.assign(b.begin() + static_cast<std::ptrdiff_t>(pos),
                            b.begin() + static_cast<std::ptrdiff_t>(pos + count * es));
      pos += count * es;
    }
    if (values_[storage].kind != Kind::array || values_[storage].text != "torch.storage")
      fail("a torch storage blob holding something else");
    return storage;
  }

  // BINPERSID in a storage blob: ('storage', type, key, location, count, view) → an empty 1-D array.
  std::uint32_t persistent_storage(std::uint32_t pid) {
    const std::vector<std::uint32_t> t = tuple(pid, "a persistent id");
    if (t.size() < 5 || text(t[0]) != "storage") fail("a persistent id that is not a storage");
    const Global* g = global_of(t[1]);
    DType dt;
    if (g && *g == Global::storage_f32)
      dt = DType::f32;
    else if (g && *g == Global::storage_f64)
      dt = DType::f64;
    else if (g && *g == Global::storage_i64)
      dt = DType::i64;
    else if (g && *g == Global::storage_i32)
      dt = DType::i32;
    else if (g && *g == Global::storage_u8)
      dt = DType::u8;
    else
      fail("a torch storage of a type this reader does not know (float, double, long, int, byte, bool)");
    const std::int64_t count = integer(t[4], "a storage's size");
    const std::string key = text(t[2]);
    if (const auto it = storages.find(key); it != storages.end()) {  // tensors sharing one storage
      if (values_[it->second].array.dtype != dt || values_[it->second].array.shape[0] != count)
        fail("torch storage '" + key + "' named twice with different types or sizes");
      return it->second;
    }
    PickleValue v;
    v.kind = Kind::array;
    v.text = "torch.storage";
    v.array.dtype = dt;
    if (zip_) {
      const ZipEntry* e = zip_->find(zip_prefix_ + "data/" + key);
      if (!e) fail("torch storage '" + key + "' is not in the archive");
      const std::uint64_t es = dtype_size(dt);
      if (count < 0 || e->size % es != 0 || e->size / es != static_cast<std::uint64_t>(count))
        fail("torch storage '" + key + "' holds " + std::to_string(e->size) + " bytes, not " + std::to_string(count) +
             " elements");
      spend_array_bytes(e->size);
      v.array.bytes = zip_->read(*e);
    } else if (count < 0 || static_cast<std::uint64_t>(count) > d_.size()) {
      fail("a torch storage larger than its file");
    }
    v.array.shape = {count};
    const std::uint32_t id = make(std::move(v));
    storages[key] = id;
    return id;
  }

  void reduce() {
    const std::uint32_t args = pop(), callable = pop();
    const Global* g = global_of(callable);
    if (!g) fail("call of a value that is not an allowed global");
    const std::vector<std::uint32_t> a = tuple(args, "the call's arguments");
    switch (*g) {
      case Global::reconstruct: {  // _reconstruct(ndarray, (0,), b'b'): an empty array, filled by BUILD
        PickleValue v;
        v.kind = Kind::object;
        v.text = "numpy.ndarray";
        push(make(std::move(v)));
        return;
      }
      case Global::dtype: {  // dtype('f8', align, copy); BUILD sets the byte order
        if (a.empty()) fail("numpy.dtype() without a type");
        const DtypeInfo info = parse_dtype(text(a[0]));
        PickleValue v;
        v.kind = Kind::object;
        v.text = "numpy.dtype";
        const std::uint32_t id = make(std::move(v));
        dtypes_[id] = info;
        push(id);
        return;
      }
      case Global::frombuffer: {  // _frombuffer(buffer, dtype, shape, order)
        if (a.size() != 4) fail("numpy _frombuffer with " + std::to_string(a.size()) + " arguments");
        const DtypeInfo* t = dtype_of(a[1]);
        if (!t) fail("numpy _frombuffer without a dtype");
        PickleValue v;
        v.kind = Kind::array;
        v.array.shape = shape_of(a[2]);
        fill_array(v.array, raw(a[0], "the array data"), *t, text(a[3]) == "F");
        push(make(std::move(v)));
        return;
      }
      case Global::load_from_bytes: {  // _load_from_bytes(blob): a storage (legacy torch.save layout)
        if (a.size() != 1) fail("_load_from_bytes with " + std::to_string(a.size()) + " arguments");
        // A storage's blob holds a storage, never another blob (nesting them overflowed the stack).
        if (torch_blob_) fail("a torch storage blob inside a storage blob");
        const std::string blob = raw(a[0], "the storage's bytes");
        spend_array_bytes(blob.size());  // the copy of the blob (a memo replay makes another)
        const std::uint32_t storage = load_torch_storage(blob);
        spend_array_bytes(values_[storage].array.bytes.size());  // each call is a new copy
        push(storage);
        return;
      }
      case Global::rebuild_tensor: {  // _rebuild_tensor_v2(storage, offset, size, stride, requires_grad, hooks, …)
        if (a.size() < 4) fail("_rebuild_tensor_v2 with " + std::to_string(a.size()) + " arguments");
        const PickleValue& st = val(a[0]);
        if (st.kind != Kind::array || st.text != "torch.storage") fail("a tensor without a storage");
        const std::int64_t offset = integer(a[1], "the tensor's storage offset");
        PickleValue v;
        v.kind = Kind::array;
        v.array.dtype = st.array.dtype;
        v.array.shape = shape_of(a[2]);
        const std::vector<std::uint32_t> strides = tuple(a[3], "the tensor's strides");
        if (strides.size() != v.array.shape.size()) fail("a tensor whose strides and sizes differ in number");
        const std::size_t es = dtype_size(st.array.dtype);
        const std::int64_t numel = st.array.size(), n = v.array.size();
        // A storage's elements follow the pickle in the legacy layout: a tensor rebuilt inside it would
        // read bytes not yet there.
        if (st.array.bytes.size() % es != 0 || st.array.bytes.size() / es != static_cast<std::uint64_t>(numel))
          fail("a tensor over a storage whose elements are not read yet");
        // Counted as doubles, the size readers widen to. A tensor larger than its storage repeats
        // elements (stride 0): a few bytes of file could otherwise stand for gigabytes.
        if (n > numel && static_cast<std::uint64_t>(n) * sizeof(double) > kMaxBroadcastBytes)
          fail("a tensor of " + std::to_string(n) + " elements over a storage of " + std::to_string(numel) +
               " (a stride-0 broadcast beyond " + std::to_string(kMaxBroadcastBytes >> 20) + " MiB)");
        spend_array_bytes(static_cast<std::uint64_t>(n) * std::max<std::size_t>(es, sizeof(double)));
        std::vector<std::int64_t> stride(strides.size());
        for (std::size_t k = 0; k < strides.size(); ++k) stride[k] = integer(strides[k], "a tensor stride");
        v.array.bytes.resize(static_cast<std::size_t>(n) * es);
        std::vector<std::int64_t> idx(v.array.shape.size(), 0);
        for (std::int64_t i = 0; i < n; ++i) {
          Int128 src = offset;  // 64-bit strides times 40-bit indices: no overflow in 128 bits
          for (std::size_t k = 0; k < idx.size(); ++k) src += static_cast<Int128>(idx[k]) * stride[k];
          if (src < 0 || src >= numel) fail("a tensor reaching outside its storage");
          std::memcpy(v.array.bytes.data() + static_cast<std::size_t>(i) * es,
                      st.array.bytes.data() + static_cast<std::size_t>(src) * es, es);
          for (std::size_t k = idx.size(); k-- > 0;) {  // next C index: the last axis varies fastest
            if (++idx[k] < v.array.shape[k]) break;
            idx[k] = 0;
          }
        }
        push(make(std::move(v)));
        return;
      }
      case Global::scalar: {  // scalar(dtype, bytes): a number
        if (a.size() != 2) fail("numpy scalar with " + std::to_string(a.size()) + " arguments");
        const DtypeInfo* t = dtype_of(a[0]);
        if (!t) fail("numpy scalar without a dtype");
        const std::string data = raw(a[1], "the scalar's data");
        if (data.size() != static_cast<std::size_t>(t->size)) fail("numpy scalar of the wrong size");
        NpyArray one;
        fill_array(one, data, *t, false);
        PickleValue v;
        const std::vector<double> d = one.to_doubles();
        if (t->kind == 'f') {
          v.kind = Kind::floating;
          v.floating = d[0];
        } else {
          v.kind = Kind::integer;
          v.integer = one.to_int64()[0];
        }
        push(make(std::move(v)));
        return;
      }
      case Global::codecs_encode: {  // encode(str, 'latin1'): Python 3 bytes at protocol 2
        if (a.size() != 2) fail("_codecs.encode with " + std::to_string(a.size()) + " arguments");
        const std::string enc = text(a[1]);
        if (enc != "latin1" && enc != "latin-1") fail("_codecs.encode to '" + enc + "' (expected latin1)");
        const std::string s = text(a[0]);
        spend_array_bytes(s.size());  // a new bytes value per call (a memo replay makes another)
        std::string out;
        for (std::size_t i = 0; i < s.size(); ++i) {
          const auto c = static_cast<unsigned char>(s[i]);
          if (c < 0x80) {
            out += static_cast<char>(c);
          } else if ((c & 0xE0) == 0xC0 && i + 1 < s.size() && c <= 0xC3) {
            out += static_cast<char>(((c & 0x1F) << 6) | (static_cast<unsigned char>(s[++i]) & 0x3F));
          } else {
            fail("_codecs.encode: a character outside Latin-1");
          }
        }
        push(make_text(std::move(out), Kind::bytes));
        return;
      }
      case Global::reconstructor: {  // _reconstructor(cls, object, state)
        if (a.size() < 2) fail("_reconstructor with too few arguments");
        push(new_object(a[0]));
        return;
      }
      case Global::set: {  // set(list) / set()
        PickleValue v;
        v.kind = Kind::list;
        if (!a.empty()) v.items = tuple(a[0], "set's items");
        add_items(v.items.size());
        push(make(std::move(v)));
        return;
      }
      case Global::bytes: {
        if (!a.empty()) fail("bytes() with arguments");
        push(make_text("", Kind::bytes));
        return;
      }
      case Global::ordered_dict: {
        PickleValue v;
        v.kind = Kind::dict;
        if (!a.empty())
          for (const std::uint32_t pair : tuple(a[0], "OrderedDict's items")) {
            add_items(2);
            const std::vector<std::uint32_t> kv = tuple(pair, "an OrderedDict item");
            if (kv.size() != 2) fail("an OrderedDict item is not a pair");
            v.items.push_back(kv[0]);
            v.items.push_back(kv[1]);
          }
        push(make(std::move(v)));
        return;
      }
      default:
        fail("call of '" + val(callable).text + "' (only numpy, scipy.sparse and chumpy objects are rebuilt)");
    }
  }

  // A new, empty instance of an allowed class (NEWOBJ, _reconstructor); BUILD fills it.
  std::uint32_t new_object(std::uint32_t cls) {
    const Global* g = global_of(cls);
    if (!g) fail("instance of a value that is not an allowed class");
    PickleValue v;
    v.text = val(cls).text;
    switch (*g) {
      case Global::csc:
      case Global::csr:
        v.kind = Kind::sparse;
        break;
      case Global::chumpy:
        v.kind = Kind::chumpy;
        break;
      case Global::ordered_dict:
        v.kind = Kind::dict;
        break;
      case Global::ndarray:
        v.kind = Kind::object;
        break;
      default:
        fail("instance of '" + v.text + "' (not a class this reader rebuilds)");
    }
    return make(std::move(v));
  }

  void build() {
    const std::uint32_t state = pop(), obj = top();
    PickleValue& o = val(obj);
    if (o.kind == Kind::object && o.text == "numpy.ndarray") return build_array(obj, state);
    if (o.kind == Kind::object && o.text == "numpy.dtype") {
      const std::vector<std::uint32_t> s = tuple(state, "the dtype state");
      if (s.size() < 2) fail("dtype state too short");
      const std::string order = text(s[1]);
      if (const auto it = dtypes_.find(obj); it != dtypes_.end()) it->second.big_endian = order == ">";
      return;
    }
    if (o.kind == Kind::sparse || o.kind == Kind::chumpy) {
      // State: the instance's __dict__, or (dict, slots) from classes with __slots__.
      std::uint32_t dict = state;
      if (val(state).kind == Kind::tuple && !val(state).items.empty()) dict = val(state).items[0];
      if (val(dict).kind != Kind::dict) fail("state of '" + o.text + "' is not a dict");
      val(obj).state = dict;
      return;
    }
    if (o.kind == Kind::dict && val(state).kind == Kind::dict) {
      const std::vector<std::uint32_t> items = val(state).items;
      add_items(items.size());
      for (const std::uint32_t i : items) val(obj).items.push_back(i);
      return;
    }
    fail("BUILD of a value this reader does not rebuild");
  }

  // An integer of n little-endian bytes as a value: wider than 8 bytes it is kept only as a marker
  // (torch.save's 10-byte magic number), a value that no integer role accepts.
  std::uint32_t long_value(std::uint64_t n) {
    if (n <= 8) return make_int(long_bytes(n));
    if (n > 16) fail("integer of " + std::to_string(n) + " bytes (at most 16 are read)");
    need(n);
    big_integer_ = std::string(reinterpret_cast<const char*>(d_.data() + pos_), n);
    pos_ += n;
    return make_text("int", Kind::object);
  }
  std::int64_t long_bytes(std::uint64_t n) {
    need(n);
    std::uint64_t v = 0;
    for (std::uint64_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(d_[pos_ + i]) << (8 * i);
    if (n > 0 && n < 8 && (d_[pos_ + n - 1] & 0x80)) v |= ~0ull << (8 * n);
    pos_ += n;
    return static_cast<std::int64_t>(v);
  }
};

std::uint32_t Machine::run(std::size_t start) {
  pos_ = start;
  stack_.clear();  // each pickle of a sequence (a torch.save blob) starts afresh
  marks_.clear();
  memo_.clear();
  memo_set_.clear();
  for (;;) {
    op_pos_ = pos_;
    if (pos_ >= d_.size()) throw InputError(what_ + ": truncated pickle (no STOP opcode)");
    const std::uint8_t op = d_[pos_++];
    switch (op) {
      case 0x80:  // PROTO
        if (const std::uint64_t p = uint_le(1); p > 5) fail("protocol " + std::to_string(p) + " (expected 2–5)");
        break;
      case 0x95:  // FRAME: an 8-byte length; the frame's opcodes follow inline
        uint_le(8);
        break;
      case '.':  // STOP
        if (stack_.size() != 1 || !marks_.empty())
          fail("STOP with " + std::to_string(stack_.size()) + " values on the stack");
        return stack_.back();
      case '(':  // MARK
        if (marks_.size() >= kMaxStack) fail("too many marks");
        marks_.push_back(stack_.size());
        break;
      case '0':  // POP
        pop();
        break;
      case '1':  // POP_MARK
        pop_mark();
        break;
      case '2':  // DUP
        push(top());
        break;
      case 'N':
        push(0);
        break;
      case 0x88:
      case 0x89: {  // NEWTRUE, NEWFALSE
        PickleValue v;
        v.kind = Kind::boolean;
        v.integer = op == 0x88;
        push(make(std::move(v)));
        break;
      }
      case 'J':
        push(make_int(static_cast<std::int32_t>(uint_le(4))));
        break;
      case 'K':
        push(make_int(static_cast<std::int64_t>(uint_le(1))));
        break;
      case 'M':
        push(make_int(static_cast<std::int64_t>(uint_le(2))));
        break;
      case 0x8a:  // LONG1
        push(long_value(uint_le(1)));
        break;
      case 0x8b: {  // LONG4
        const std::uint64_t n = uint_le(4);
        push(long_value(n));
        break;
      }
      case 'I':
      case 'L': {  // INT, LONG (text): decimal, "01"/"00" for True/False, LONG ends in L
        std::string s = line();
        if (!s.empty() && s.back() == 'L') s.pop_back();
        try {
          std::size_t used = 0;
          const long long v = std::stoll(s, &used);
          if (used != s.size()) throw std::invalid_argument(s);
          push(make_int(v));
        } catch (const std::exception&) {
          fail("bad integer '" + s.substr(0, 32) + "'");
        }
        break;
      }
      case 'G': {  // BINFLOAT: big-endian double
        need(8);
        std::uint64_t bits = 0;
        for (int i = 0; i < 8; ++i) bits = (bits << 8) | d_[pos_ + i];
        pos_ += 8;
        PickleValue v;
        v.kind = Kind::floating;
        std::memcpy(&v.floating, &bits, 8);
        push(make(std::move(v)));
        break;
      }
      case 'F': {  // FLOAT (text)
        const std::string s = line();
        PickleValue v;
        v.kind = Kind::floating;
        try {
          v.floating = std::stod(s);
        } catch (const std::exception&) {
          fail("bad float '" + s.substr(0, 32) + "'");
        }
        push(make(std::move(v)));
        break;
      }
      case 'U':  // SHORT_BINSTRING (Python 2 str)
        push(make_text(bytes(uint_le(1)), Kind::text, true));
        break;
      case 'T':  // BINSTRING
        push(make_text(bytes(uint_le(4)), Kind::text, true));
        break;
      case 0x8c:  // SHORT_BINUNICODE
        push(make_text(bytes(uint_le(1)), Kind::text));
        break;
      case 'X':
        push(make_text(bytes(uint_le(4)), Kind::text));
        break;
      case 0x8d:
        push(make_text(bytes(uint_le(8)), Kind::text));
        break;
      case 'C':  // SHORT_BINBYTES
        push(make_text(bytes(uint_le(1)), Kind::bytes));
        break;
      case 'B':
        push(make_text(bytes(uint_le(4)), Kind::bytes));
        break;
      case 0x8e:  // BINBYTES8
      case 0x96:  // BYTEARRAY8
        push(make_text(bytes(uint_le(8)), Kind::bytes));
        break;
      case ']':
      case ')':
      case '}':
      case 0x8f: {  // EMPTY_LIST, EMPTY_TUPLE, EMPTY_DICT, EMPTY_SET (a set is read as a list)
        PickleValue v;
        v.kind = op == ')' ? Kind::tuple : op == '}' ? Kind::dict : Kind::list;
        push(make(std::move(v)));
        break;
      }
      case 'l':
      case 't':
      case 0x91: {  // LIST, TUPLE, FROZENSET from the marked items
        PickleValue v;
        v.kind = op == 't' ? Kind::tuple : Kind::list;
        v.items = pop_mark();
        push(make(std::move(v)));
        break;
      }
      case 0x85:
      case 0x86:
      case 0x87: {  // TUPLE1..3
        PickleValue v;
        v.kind = Kind::tuple;
        v.items.resize(op - 0x84);
        for (std::size_t i = v.items.size(); i-- > 0;) v.items[i] = pop();
        push(make(std::move(v)));
        break;
      }
      case 'd': {  // DICT from marked key, value pairs
        PickleValue v;
        v.kind = Kind::dict;
        v.items = pop_mark();
        if (v.items.size() % 2) fail("DICT with an odd number of items");
        push(make(std::move(v)));
        break;
      }
      case 'a': {  // APPEND
        const std::uint32_t item = pop();
        const std::uint32_t list = top();
        if (val(list).kind != Kind::list) fail("APPEND to a value that is not a list");
        val(list).items.push_back(item);
        break;
      }
      case 'e':
      case 0x90: {  // APPENDS, ADDITEMS
        std::vector<std::uint32_t> items = pop_mark();
        const std::uint32_t list = top();
        if (val(list).kind != Kind::list) fail("APPENDS to a value that is not a list");
        add_items(items.size());
        val(list).items.insert(val(list).items.end(), items.begin(), items.end());
        break;
      }
      case 's': {  // SETITEM
        const std::uint32_t value = pop(), key = pop();
        const std::uint32_t dict = top();
        if (val(dict).kind != Kind::dict) fail("SETITEM on a value that is not a dict");
        val(dict).items.push_back(key);
        val(dict).items.push_back(value);
        break;
      }
      case 'u': {  // SETITEMS
        std::vector<std::uint32_t> items = pop_mark();
        if (items.size() % 2) fail("SETITEMS with an odd number of items");
        const std::uint32_t dict = top();
        if (val(dict).kind != Kind::dict) fail("SETITEMS on a value that is not a dict");
        add_items(items.size());
        val(dict).items.insert(val(dict).items.end(), items.begin(), items.end());
        break;
      }
      case 'c':
      case 0x93: {  // GLOBAL (two lines), STACK_GLOBAL (two strings)
        std::string module, name;
        if (op == 'c') {
          module = line();
          name = line();
        } else {
          name = text(pop());
          module = text(pop());
        }
        Global g;
        if (!lookup_global(module, name, g))
          fail("global '" + module + "." + name +
               "' is not allowed (this reader rebuilds only numpy arrays, scipy.sparse matrices and chumpy objects)");
        PickleValue v;
        v.kind = Kind::object;
        v.text = module + "." + name;
        const std::uint32_t id = make(std::move(v));
        globals_[id] = g;
        push(id);
        break;
      }
      case 'R':
        reduce();
        break;
      case 0x81: {  // NEWOBJ: cls.__new__(cls, *args)
        pop();
        const std::uint32_t cls = pop();
        push(new_object(cls));
        break;
      }
      case 0x92: {  // NEWOBJ_EX
        pop();
        pop();
        const std::uint32_t cls = pop();
        push(new_object(cls));
        break;
      }
      case 'b':
        build();
        break;
      case 'q':
        put(uint_le(1));
        break;
      case 'r':
        put(uint_le(4));
        break;
      case 0x94:  // MEMOIZE
        put(memo_.size());
        break;
      case 'p':  // PUT (text)
        put(memo_index_line());
        break;
      case 'h':
        get(uint_le(1));
        break;
      case 'j':
        get(uint_le(4));
        break;
      case 'g':  // GET (text)
        get(memo_index_line());
        break;
      case 'Q':
        if (torch_blob_ || zip_) {
          push(persistent_storage(pop()));
          break;
        }
        fail("a persistent id outside a torch.save file");
      case 'P':
        fail("a text persistent id (protocol 0)");
      case 0x97:
      case 0x98:
        fail("an out-of-band buffer (protocol 5 buffers are not read)");
      case 'S':
      case 'V':
      case 'i':
      case 'o':
        fail(std::string("protocol 0/1 opcode '") + static_cast<char>(op) + "' (re-save with protocol 2 or later)");
      default: {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", op);
        fail(std::string("unknown opcode ") + hex);
      }
    }
  }
}

std::string describe(const PickleValue& v) {
  switch (v.kind) {
    case Kind::none:
      return "None";
    case Kind::boolean:
      return "a bool";
    case Kind::integer:
      return "an integer";
    case Kind::floating:
      return "a float";
    case Kind::text:
      return "a string";
    case Kind::bytes:
      return "bytes";
    case Kind::list:
      return "a list";
    case Kind::tuple:
      return "a tuple";
    case Kind::dict:
      return "a dict";
    case Kind::array:
      return "an array";
    case Kind::sparse:
      return "a sparse matrix";
    case Kind::chumpy:
      return "a chumpy object";
    case Kind::object:
      return "a " + v.text;
  }
  return "a value";
}

}  // namespace

Pickle::Pickle(std::span<const std::uint8_t> data, const std::string& what)
    : what_(what), size_(data.size()), array_budget_(8 * size_ + kMaxDenseElements * sizeof(double)) {
  values_.push_back(PickleValue{});  // id 0: None
  static const std::uint8_t legacy[] = {0x80, 0x02, 0x8a, 0x0a, 0x6c, 0xfc, 0x9c, 0x46, 0xf9, 0x20, 0x6a, 0xa8};
  if (data.size() >= sizeof legacy && std::equal(legacy, legacy + sizeof legacy, data.begin()))
    throw InputError(
        what + ": a legacy torch.save file (PyTorch before 1.6): re-save it with torch.save in a current PyTorch");
  if (!looks_like_zip(data)) {
    Budget budget = Budget::for_file(data.size());
    Machine m(data, what_, values_, budget);
    root_ = m.run();
    return;
  }
  // torch.save's zip layout (PyTorch ≥ 1.6): ARCHIVE/data.pkl, whose persistent ids name the storages
  // ARCHIVE/data/KEY (raw elements, in the byte order ARCHIVE/byteorder names; little when absent).
  const ZipReader zip(data, what, "torch.save (zip) archive");
  const ZipEntry* pkl = nullptr;
  for (const ZipEntry& e : zip.entries()) {
    const std::size_t slash = e.name.find('/');
    if (e.name == "data.pkl" || (slash != std::string::npos && e.name.substr(slash) == "/data.pkl")) {
      pkl = &e;
      break;
    }
  }
  if (!pkl) throw InputError(what + ": a zip archive without data.pkl (an .npz?), not a torch.save file");
  const std::string prefix = pkl->name.substr(0, pkl->name.size() - 8);
  if (const ZipEntry* order = zip.find(prefix + "byteorder")) {
    if (order->size > 16) throw InputError(what + ": " + order->name + " is not a byte order");
    const std::vector<std::uint8_t> b = zip.read(*order);
    if (std::string(b.begin(), b.end()) != "little")
      throw InputError(what + ": a torch.save file in big-endian byte order (re-save it on a little-endian machine)");
  }
  if (pkl->size > 8 * static_cast<std::uint64_t>(data.size()) + (std::uint64_t{64} << 20))
    throw InputError(what + ": " + pkl->name + " declares " + std::to_string(pkl->size) +
                     " bytes, more than the file allows");
  const std::vector<std::uint8_t> program = zip.read(*pkl);
  const std::string where = what_ + ":" + pkl->name;  // Machine keeps a reference
  Budget budget = Budget::for_file(data.size());
  Machine m(program, where, values_, budget);
  m.read_storages_from(&zip, prefix);
  root_ = m.run();
}

std::string Pickle::text_of(const PickleValue& v) const {
  if (v.kind != Kind::text) return "";
  return v.latin1 ? latin1_to_utf8(v.text) : v.text;
}

const PickleValue* Pickle::find(const PickleValue& dict, const std::string& key) const {
  if (dict.kind != Kind::dict) return nullptr;
  const PickleValue* found = nullptr;
  for (std::size_t i = 0; i + 1 < dict.items.size(); i += 2)
    if (text_of(at(dict.items[i])) == key) found = &at(dict.items[i + 1]);  // the last one wins, as in Python
  return found;
}

NpyArray Pickle::to_array(const PickleValue& v, const std::string& key) const {
  return to_array(v, key, 0, array_budget_);
}

NpyArray Pickle::to_array(const PickleValue& v, const std::string& key, int depth, std::uint64_t& budget) const {
  const std::string where = what_ + ":" + key;
  // A chumpy object holds an array; a sparse matrix holds arrays; nothing deeper is read (a cycle ends here).
  if (depth > 4) throw InputError(where + ": arrays nested too deeply (a cycle?)");
  const auto spend = [&](std::uint64_t bytes) {
    if (bytes > budget) throw InputError(where + ": the arrays would take more memory than the file allows");
    budget -= bytes;
  };
  switch (v.kind) {
    case Kind::array:
      spend(v.array.bytes.size());
      return v.array;
    case Kind::integer:
    case Kind::boolean:
    case Kind::floating: {
      const double x = v.kind == Kind::floating ? v.floating : static_cast<double>(v.integer);
      return NpyArray::from_doubles(std::span<const double>(&x, 1), {});
    }
    case Kind::list:
    case Kind::tuple: {
      std::vector<double> xs;
      for (const std::uint32_t i : v.items) {
        const PickleValue& e = at(i);
        if (e.kind == Kind::floating)
          xs.push_back(e.floating);
        else if (e.kind == Kind::integer || e.kind == Kind::boolean)
          xs.push_back(static_cast<double>(e.integer));
        else
          throw InputError(where + ": a list holding " + describe(e) + " (expected numbers)");
      }
      spend(xs.size() * sizeof(double));
      return NpyArray::from_doubles(xs, {static_cast<std::int64_t>(xs.size())});
    }
    case Kind::chumpy: {
      const PickleValue* x = v.state ? find(at(v.state), "x") : nullptr;
      if (!x) throw InputError(where + ": a chumpy object without its array (state key 'x')");
      return to_array(*x, key, depth + 1, budget);
    }
    case Kind::sparse: {
      const PickleValue* st = v.state ? &at(v.state) : nullptr;
      const PickleValue* data = st ? find(*st, "data") : nullptr;
      const PickleValue* indices = st ? find(*st, "indices") : nullptr;
      const PickleValue* indptr = st ? find(*st, "indptr") : nullptr;
      const PickleValue* shape = st ? find(*st, "_shape") : nullptr;
      if (!shape && st) shape = find(*st, "shape");
      if (!data || !indices || !indptr || !shape)
        throw InputError(where + ": a sparse matrix without data, indices, indptr and _shape");
      const std::vector<std::int64_t> dims = to_array(*shape, key + "._shape", depth + 1, budget).to_int64();
      if (dims.size() != 2 || dims[0] < 0 || dims[1] < 0)
        throw InputError(where + ": a sparse matrix whose shape is not two sizes");
      if (dims[0] > 0 && dims[1] > kMaxDenseElements / dims[0])
        throw InputError(where + ": a sparse matrix of " + std::to_string(dims[0]) + "×" + std::to_string(dims[1]) +
                         " is too large to make dense");
      const bool csc = v.text.find("csc") != std::string::npos;
      const std::int64_t outer = csc ? dims[1] : dims[0], inner = csc ? dims[0] : dims[1];
      const std::vector<double> values = to_array(*data, key + ".data", depth + 1, budget).to_doubles();
      const std::vector<std::int64_t> idx = to_array(*indices, key + ".indices", depth + 1, budget).to_int64();
      const std::vector<std::int64_t> ptr = to_array(*indptr, key + ".indptr", depth + 1, budget).to_int64();
      if (static_cast<std::int64_t>(ptr.size()) != outer + 1 || values.size() != idx.size() || ptr.front() != 0 ||
          ptr.back() != static_cast<std::int64_t>(idx.size()))
        throw InputError(where + ": inconsistent sparse matrix (indptr, indices and data disagree)");
      // Every indptr step checked before any index is read: with [0, 5, 0] the first row would read past
      // indices before the second step's decrease is seen.
      for (std::int64_t o = 0; o < outer; ++o)
        if (ptr[o] > ptr[o + 1]) throw InputError(where + ": sparse indptr is not increasing");
      spend(static_cast<std::uint64_t>(dims[0] * dims[1]) * sizeof(double));
      std::vector<double> dense(static_cast<std::size_t>(dims[0] * dims[1]), 0.0);
      for (std::int64_t o = 0; o < outer; ++o) {
        for (std::int64_t k = ptr[o]; k < ptr[o + 1]; ++k) {
          if (idx[k] < 0 || idx[k] >= inner) throw InputError(where + ": sparse index out of range");
          const std::int64_t r = csc ? idx[k] : o, c = csc ? o : idx[k];
          dense[static_cast<std::size_t>(r * dims[1] + c)] += values[k];
        }
      }
      return NpyArray::from_doubles(dense, {dims[0], dims[1]});
    }
    default:
      throw InputError(where + ": " + describe(v) + " (expected an array)");
  }
}

NpzArchive Pickle::arrays() const {
  const PickleValue& r = root();
  if (r.kind != Kind::dict) throw InputError(what_ + ": the pickle holds " + describe(r) + " (expected a dict)");
  NpzArchive out;
  std::uint64_t& budget = array_budget_;
  for (std::size_t i = 0; i + 1 < r.items.size(); i += 2) {
    const PickleValue& k = at(r.items[i]);
    const PickleValue& v = at(r.items[i + 1]);
    if (k.kind != Kind::text) continue;
    const bool arrayish = v.kind == Kind::array || v.kind == Kind::chumpy || v.kind == Kind::sparse ||
                          v.kind == Kind::integer || v.kind == Kind::floating;
    if (arrayish) out[text_of(k)] = to_array(v, text_of(k), 0, budget);
  }
  return out;
}

bool looks_like_pickle(std::span<const std::uint8_t> data) {
  return data.size() >= 2 && data[0] == 0x80 && data[1] >= 2 && data[1] <= 5;
}

Pickle read_pickle_file(const std::string& path) {
  const std::vector<std::uint8_t> bytes = read_binary_file(path, "pickle");
  return Pickle(bytes, path);
}

}  // namespace imuposer
