// An option's value is wrong or missing, said in the library's terms: `option` is the field of the
// library's options struct ("val_fraction", "up"), and the message holds the placeholder character
// U+001F ("\x1f" in the literals) where the option is named — a control character that paths and values
// joined into the message do not hold, so user text is never mistaken for it. what() names the field;
// a program shows message_with(its own name for the option) instead (the CLI's flags:
// cli/flag_names.h), so libraries never name command-line flags.
#pragma once
#include <string>

#include "imuposer/core/error.h"

namespace imuposer {

class OptionError : public InputError {
 public:
  static constexpr char kPlaceholder = '\x1f';
  OptionError(std::string option, std::string text)
      : InputError(substitute(text, option)), option_(std::move(option)), text_(std::move(text)) {}

  const std::string& option() const { return option_; }
  std::string message_with(const std::string& name) const { return substitute(text_, name); }

 private:
  static std::string substitute(const std::string& text, const std::string& name) {
    std::string out;
    for (const char c : text) {
      if (c == kPlaceholder)
        out += name;
      else
        out += c;
    }
    return out;
  }
  std::string option_, text_;
};

}  // namespace imuposer
