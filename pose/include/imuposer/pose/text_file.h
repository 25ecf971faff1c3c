// Reading a whole text file, with errors that name it.
#pragma once
#include <string>

namespace imuposer {

// The file's bytes. InputError "PATH: cannot open KIND" (or "cannot read") otherwise.
std::string read_text_file(const std::string& path, const std::string& kind);

}  // namespace imuposer
