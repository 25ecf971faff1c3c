// Whole files: reading with errors that name the file (only regular files, with a size bound, so a
// FIFO, a device or a folder is refused instead of blocking or growing without bound), and atomic
// writing (a hidden temporary next to the target, unique to this process and call, renamed into
// place only when complete and every byte is known to be written, so a failure, a full disk, a kill
// or a second process writing the same target never leaves a partial file under the target's name).
#pragma once
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace imuposer {

// The largest file read whole (text or binary) unless a caller passes its own bound.
constexpr std::uint64_t kMaxReadBytes = 1ull << 30;

// InputError "PATH: no such file" / "PATH: not a regular file (a folder|a FIFO|a device …); expected KIND"
// unless `path` names a regular file (symlinks followed).
void require_regular_file(const std::string& path, const std::string& kind);
// The same check, giving the file's size in bytes.
std::uint64_t regular_file_size(const std::string& path, const std::string& kind);

// The file's bytes. InputError "PATH: cannot open KIND" (or "cannot read", or "larger than … bytes")
// otherwise; refuses what require_regular_file refuses.
std::string read_text_file(const std::string& path, const std::string& kind, std::uint64_t max_bytes = kMaxReadBytes);
std::vector<std::uint8_t> read_binary_file(const std::string& path, const std::string& kind,
                                           std::uint64_t max_bytes = kMaxReadBytes);

// The descriptor `path` names when it is one of this process's own streams (/dev/stdout,
// /dev/stderr, /dev/fd/N, /proc/self/fd/N), else −1.
int own_descriptor(const std::string& path);

// Whether write_file_atomically writes `path` directly instead of through a temporary: one of this
// process's streams (own_descriptor), a FIFO or a character device (symlinks followed).
bool written_directly(const std::string& path);

// Where an atomic write of `path` lands: a symlink (or a chain of them) is followed to the file it
// names, so the output replaces that file and the link stays a link (a dangling link: the file it
// would name; a link to a folder is itself replaced, as a folder is). InputError "PATH: a FIFO, not a
// regular file; …" for a FIFO, device, socket or standard stream: the rename would put a plain file
// in its place.
std::string output_target(const std::string& path);

// A fresh hidden temporary for writing `path` (beside output_target(path); its errors): DIR/.NAME.PID-TOKEN-N.tmp
// (TOKEN random per process), with NAME shortened (at a UTF-8 character boundary) so the whole name stays within the
// usual 255-byte file-name limit. Unique per process and per call, also across hosts sharing a folder.
std::string temporary_path_for(const std::string& path);

// Every temporary (file or folder) temporary_path_for made for `path`, of any process, in name order.
std::vector<std::string> temporaries_of(const std::string& path);

// Removes every temporary (file or folder) temporary_path_for made for `path`, of any process: for a
// caller that knows no one else writes `path` now (it holds the item's lock), so what is left is
// from a killed run.
void remove_temporaries_of(const std::string& path);

// Creates `path` and its parents; InputError "PATH: cannot create the folder (reason)" otherwise.
void ensure_directory(const std::string& path);

// Writes `content` to `path` atomically (through temporary_path_for). InputError "PATH: cannot write"
// (with the reason where known); the temporary is removed on failure. A standard stream
// (own_descriptor), a FIFO or a character device is written directly — there is no file to replace —
// and a FIFO without a reader is refused ("PATH: a FIFO with no reader") rather than waited on.
void write_text_file(const std::string& path, const std::string& content);

// Atomic write through a stream: `write(out)` fills it; the stream's state is checked after the
// last byte and after closing. Same errors as write_text_file.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Renames a finished temporary onto output_target(path); InputError naming `path` on failure (the
// temporary is removed).
void rename_into_place(const std::string& temporary, const std::string& path);

}  // namespace imuposer
