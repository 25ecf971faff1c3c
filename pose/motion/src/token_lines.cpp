#include "token_lines.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "imuposer/core/error.h"

namespace imuposer {

std::vector<TokenLine> split_token_lines(std::string_view text, char comment) {
  std::vector<TokenLine> lines;
  int number = 1;
  std::size_t i = 0;
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v' || c == '\0'; };
  while (i <= text.size()) {
    const std::size_t end = std::min(text.find('\n', i), text.size());
    TokenLine line;
    line.number = number;
    std::size_t k = i;
    while (k < end) {
      while (k < end && space(text[k])) ++k;
      if (k >= end) break;
      if (text[k] == '{' || text[k] == '}') {
        line.tokens.push_back(text.substr(k, 1));
        ++k;
        continue;
      }
      const std::size_t start = k;
      while (k < end && !space(text[k]) && text[k] != '{' && text[k] != '}') ++k;
      line.tokens.push_back(text.substr(start, k - start));
    }
    if (!line.tokens.empty() && !(comment && line.tokens[0][0] == comment)) lines.push_back(std::move(line));
    ++number;
    if (end >= text.size()) break;
    i = end + 1;
  }
  return lines;
}

double parse_number(std::string_view token, const std::string& where) {
  double value = 0;
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars takes no leading '+'
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ptr != end || (ec != std::errc() && ec != std::errc::result_out_of_range))
    throw InputError(where + ": '" + std::string(token.substr(0, 40)) + "' is not a number");
  if (ec == std::errc::result_out_of_range) value = HUGE_VAL;  // overflow: not finite, flagged as a bad value
  return value;
}

double parse_finite(std::string_view token, const std::string& where) {
  const double v = parse_number(token, where);
  if (!std::isfinite(v))
    throw InputError(where + ": '" + std::string(token.substr(0, 40)) + "' is not a finite number");
  return v;
}

long parse_count(std::string_view token, long max, const std::string& where) {
  long value = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || ptr != token.data() + token.size() || value < 0 || value > max)
    throw InputError(where + ": '" + std::string(token.substr(0, 40)) + "' is not a count from 0 to " +
                     std::to_string(max));
  return value;
}

}  // namespace imuposer
