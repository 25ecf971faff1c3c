// Python pickles (protocols 2–5, as Python 2 and 3 write them) read into a tree of values, for the
// files researchers hold: the official SMPL model .pkl, DIP-IMU's per-sequence .pkl, and pickles of
// torch tensors (the IMUPoser dataset's layout).
//
// Written by hand because no Debian C++ library reads pickles. libtorch's unpickler reads torch.save
// files, but only inside imuposer-model (the `imuposer` program links no libtorch, by design) and it
// trusts its input (it aborts or allocates what a hostile file declares); this reader is bounded and fuzzed. A pickle
// is a program for a stack machine that may call any Python global; this reader runs none: it knows an allow-list of
// globals and builds their results itself —
//   numpy arrays (numpy.core.multiarray._reconstruct / numpy._core…, _frombuffer (protocol 5), numpy.dtype,
//     numpy scalars;
//     little/big endian, C/Fortran order; dtypes f4 f8 i1 i2 i4 i8 u1 u2 u4 u8 b1; object arrays refused),
//   scipy.sparse CSC/CSR matrices (scipy.sparse.csc / _csc / csr / _csr),
//   chumpy Ch objects (chumpy.ch.Ch: the array they hold, state key `x`),
//   torch tensors pickled with pickle.dump (torch._utils._rebuild_tensor_v2 over storages that are legacy
//     torch.save blobs, torch.storage._load_from_bytes; float, double, long, int, byte, bool; any strides),
//     and torch.save files themselves (a zip: ARCHIVE/data.pkl over storages ARCHIVE/data/KEY) — the
//     official preprocessing's pose.pt, vacc.pt, … and its 25 fps dicts,
//   collections.OrderedDict, sets (as lists), bytes through _codecs.encode (Python 3 at protocol 2),
//   objects rebuilt through copy_reg/copyreg._reconstructor or NEWOBJ.
// Every other global is a one-line error naming it. Python 2 `str` (BINSTRING) is kept as its bytes and
// read as Latin-1 text where text is needed. Bounds: declared lengths are checked against the bytes
// left before anything is allocated; the stack, memo, container items (a dict BUILT from itself
// doubles) and array bytes (one bytes value may fill many arrays) are capped; values live in one
// arena of indices (reading them does not recurse); to_array follows at most 4 levels (chumpy → x,
// sparse → data), so a cycle is an error, not a crash.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "imuposer/core/npy.h"
#include "imuposer/core/npz.h"

namespace imuposer {

struct PickleValue {
  enum class Kind { none, boolean, integer, floating, text, bytes, list, tuple, dict, array, sparse, chumpy, object };
  Kind kind = Kind::none;
  std::int64_t integer = 0;  // integer, boolean
  double floating = 0;
  std::string text;                  // text (UTF-8), bytes (raw); object: its class "module.name"
  std::vector<std::uint32_t> items;  // list, tuple; dict: key, value, key, value …
  NpyArray array;                    // array; sparse and chumpy: filled on BUILD
  bool latin1 = false;               // text from a Python 2 str: `text` holds the raw bytes
  std::uint32_t state = 0;           // object, sparse, chumpy: the value BUILD gave (0: none yet)
};

class Pickle {
 public:
  // Runs the pickle in `data`, or a torch.save zip's data.pkl. `what` names the source in errors
  // ("s_01/01.pkl"). Throws InputError.
  Pickle(std::span<const std::uint8_t> data, const std::string& what);

  const PickleValue& root() const { return values_[root_]; }
  const PickleValue& at(std::uint32_t id) const { return values_.at(id); }
  const std::string& what() const { return what_; }

  // The value under `key` of a dict (Python 2 or 3 string keys); nullptr when absent or not a dict.
  const PickleValue* find(const PickleValue& dict, const std::string& key) const;
  // A dict value as text (UTF-8; Python 2 strings from Latin-1).
  std::string text_of(const PickleValue& v) const;

  // `v` as an array: a numpy array, a chumpy object's array, a sparse matrix made dense (refused above
  // 2^24 elements), a number (0-d, f64) or a flat list/tuple of numbers (1-d, f64). Throws naming `key`,
  // also once all results together would exceed the budget below.
  NpyArray to_array(const PickleValue& v, const std::string& key) const;

  // The root dict's entries that are arrays by to_array (others — strings, nested dicts — left out),
  // keyed by their text; from the same budget as to_array.
  // Throws when the root is not a dict.
  NpzArchive arrays() const;

 private:
  // `depth`: chumpy/sparse nesting so far (bounded: cycles end); `budget`: bytes the results may still take.
  NpyArray to_array(const PickleValue& v, const std::string& key, int depth, std::uint64_t& budget) const;

  std::string what_;
  std::uint64_t size_ = 0;  // the pickle's bytes
  // What to_array/arrays results may still take, all calls together: 8× the file plus one dense
  // 2^24-element matrix (a list of one tensor 40 times is 40 copies).
  mutable std::uint64_t array_budget_ = 0;
  std::vector<PickleValue> values_;  // the arena; values_[0] is None
  std::uint32_t root_ = 0;
};

// True when `data` starts like a binary pickle (PROTO opcode 0x80, protocol 2–5).
bool looks_like_pickle(std::span<const std::uint8_t> data);

// Reads the whole file and runs it (Pickle), with the path as `what`; throws InputError naming the
// path for a missing or unreadable file.
Pickle read_pickle_file(const std::string& path);

}  // namespace imuposer
