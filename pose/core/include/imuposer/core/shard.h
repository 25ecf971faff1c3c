// Shards of a run that splits across processes or machines (`report`, `eval`, `synth` --shard K/N).
#pragma once
#include <string>

namespace imuposer {

// "K/N" → shard K of N (1 ≤ K ≤ N ≤ 1000000); OptionError("shard") otherwise.
void parse_shard(const std::string& text, int& shard, int& shards);

}  // namespace imuposer
