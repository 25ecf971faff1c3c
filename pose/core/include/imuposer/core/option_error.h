// An option's value is wrong or missing, said in the library's terms: `option` is the field of the
// library's options struct ("val_fraction", "up"), and the message holds "{}" where the option is named.
// what() names the field; a program shows message_with(its own name for the option) instead (the CLI's
// flags: cli/flag_names.h), so libraries never name command-line flags.
#pragma once
#include <string>

#include "imuposer/core/error.h"

namespace imuposer {

class OptionError : public InputError {
 public:
  OptionError(std::string option, std::string text)
      : InputError(substitute(text, option)), option_(std::move(option)), text_(std::move(text)) {}

  const std::string& option() const { return option_; }
  std::string message_with(const std::string& name) const { return substitute(text_, name); }

 private:
  static std::string substitute(const std::string& text, const std::string& name) {
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text.compare(i, 2, "{}") == 0) {
        out += name;
        ++i;
      } else {
        out += text[i];
      }
    }
    return out;
  }
  std::string option_, text_;
};

}  // namespace imuposer
