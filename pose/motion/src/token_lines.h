// Whitespace-separated tokens of a text file, line by line: the shared lexer of the BVH and ASF/AMC
// readers (internal to the pose library). CR before LF is whitespace (HDM05 files are CRLF); bytes
// are kept as they are (HDM05 is Latin-1; names are compared byte for byte). Braces are tokens of
// their own even when glued to a word ("Hips{").
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "imuposer/core/text_file.h"

namespace imuposer {

struct TokenLine {
  int number = 0;                        // 1-based line number in the file
  std::vector<std::string_view> tokens;  // views into the text; never empty
};

// Blank lines are skipped; so are lines whose first token starts with `comment` (when not 0).
std::vector<TokenLine> split_token_lines(std::string_view text, char comment = 0);

// `token` as a number; accepts "nan"/"inf" (a bad frame is detected later), throws InputError
// "WHERE: 'TOKEN' is not a number" otherwise.
double parse_number(std::string_view token, const std::string& where);
// A finite number (offsets, lengths, frame times).
double parse_finite(std::string_view token, const std::string& where);
// A non-negative integer up to `max`.
long parse_count(std::string_view token, long max, const std::string& where);

}  // namespace imuposer
