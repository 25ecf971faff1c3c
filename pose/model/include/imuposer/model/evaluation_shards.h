// `eval --shard K/N` and `eval --merge` (issue 30): an evaluation split across processes or machines that
// see the same folders. Shard K scores the motions whose index mod N is K − 1 (evaluation.h) and writes
// OUT.parts/shard-K-of-N.json: its per-motion records and the digest of the run's inputs (the model's weights
// and metadata, the body, every motion's and recorded IMU file's path, size and modification time, the
// combinations and the options that change a number). The shard that finds every one of the N files present
// with its digest merges them (under OUT.parts/.merge.lock, so shards finishing together merge one after the
// other, writing the same bytes), and
// `--merge` with the same inputs does the same on demand: results.json is then byte for byte the one an
// unsharded run writes (the records round-trip exactly through JSON; aggregation runs in motion order).
// The parts stay (a merge can be repeated); remove OUT.parts when done.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/model/evaluation.h"
#include "imuposer/model/pose_model.h"

namespace imuposer {

// OUT's parts folder: OUT + ".parts".
std::string eval_parts_dir(const std::string& out);

// The digest of everything that makes an evaluation's numbers (see above).
// `model_path`: the model's file ("" for the shipped model).
std::string eval_run_digest(const PoseModel& model, const BodyModel& body, const EvalOptions& options,
                            const std::string& model_path = "");

// Writes shard K of N's records (atomically; a rerun of that shard replaces them).
void write_eval_shard(const std::string& parts_dir, const std::string& digest, int shard, int shards,
                      const std::vector<ClipEvaluation>& records);

// The merged results. `shards` = 0 (`--merge`): the count the folder's files give; InputError naming the file for
// a shard of another run (a different digest), counts that differ between files, a damaged file, the first
// missing shard, or "no shards" when the folder holds none. `shards` = N (a shard that just finished): nullopt
// while a shard of N is missing or still another run's.
std::optional<EvalResults> merge_eval_shards(const std::string& parts_dir, const std::string& digest,
                                             const EvalOptions& options, int shards = 0);

}  // namespace imuposer
