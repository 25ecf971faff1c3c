// Text from files and arguments made safe for a one-line message on a terminal: every error line the CLI
// prints and the pickle reader's quotes of a file's bytes.
#pragma once
#include <string>
#include <string_view>

namespace imuposer {

// `s` on one line with nothing a terminal acts on: a newline as \n, a carriage return as \r, other control
// bytes (C0, DEL, and C1 written as UTF-8) and bytes that are not UTF-8 as \xNN; valid UTF-8 text as it is.
// (An ESC from a file would drive the terminal; a NUL would cut an exception's what() short.)
std::string printable_text(std::string_view s);

}  // namespace imuposer
