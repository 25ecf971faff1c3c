#include "imuposer/core/shard.h"

#include <regex>
#include <stdexcept>

#include "imuposer/core/option_error.h"

namespace imuposer {

void parse_shard(const std::string& text, int& shard, int& shards) {
  const std::regex re(R"((\d+)/(\d+))");
  std::smatch m;
  if (!std::regex_match(text, m, re)) throw OptionError("shard", "\x1f '" + text + "': expected K/N, e.g. 2/8");
  try {
    shard = std::stoi(m[1]);
    shards = std::stoi(m[2]);
  } catch (const std::out_of_range&) {
    throw OptionError("shard", "\x1f '" + text + "': K and N must be at most 1000000");
  }
  if (shards > 1000000) throw OptionError("shard", "\x1f '" + text + "': K and N must be at most 1000000");
  if (shards < 1 || shard < 1 || shard > shards) throw OptionError("shard", "\x1f '" + text + "': K must be 1 … N");
}

}  // namespace imuposer
