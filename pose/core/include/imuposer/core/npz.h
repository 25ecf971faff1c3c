// NumPy .npz archives (zip of .npy members) over libzip: stored and deflated entries.
#pragma once
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "imuposer/core/npy.h"

namespace imuposer {

// Key → array; keys are member names without the ".npy" suffix. Sorted, so writing is deterministic.
using NpzArchive = std::map<std::string, NpyArray>;

// Reads `path`. Throws InputError naming the path (and member) when the file is missing, not a zip,
// truncated, or holds a bad member. Members of an unsupported dtype (strings such as SMPL-H's
// `bs_type`, pickled objects) become placeholders (NpyArray::unsupported) that npz_get refuses.
NpzArchive read_npz(const std::string& path);
// Same, from bytes in memory; `what` names the source in errors.
NpzArchive read_npz_bytes(std::span<const std::uint8_t> data, const std::string& what);

// Writes `archive` to `path` atomically (a temporary file in the same folder, renamed when complete),
// deflated unless `compress` is false. Member timestamps are fixed, so equal input gives equal bytes.
void write_npz(const std::string& path, const NpzArchive& archive, bool compress = true);

// Looks up `key`, throwing InputError "PATH: missing key 'KEY'" when absent, or the dtype error
// when it is a placeholder.
const NpyArray& npz_get(const NpzArchive& archive, const std::string& key, const std::string& what);

}  // namespace imuposer
