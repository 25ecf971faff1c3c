// Whole text files: reading with errors that name the file, and atomic writing (a hidden temporary
// next to the target, renamed into place only when complete, so a failure leaves no partial file).
#pragma once
#include <string>

namespace imuposer {

// The file's bytes. InputError "PATH: cannot open KIND" (or "cannot read") otherwise.
std::string read_text_file(const std::string& path, const std::string& kind);

// The hidden temporary used while writing `path`: DIR/.NAME.tmp.
std::string temporary_path_for(const std::string& path);

// Writes `content` to `path` atomically (through temporary_path_for). InputError "PATH: cannot write"
// (with the reason where known); the temporary is removed on failure.
void write_text_file(const std::string& path, const std::string& content);

// Renames a finished temporary onto `path`; InputError naming `path` on failure.
void rename_into_place(const std::string& temporary, const std::string& path);

}  // namespace imuposer
