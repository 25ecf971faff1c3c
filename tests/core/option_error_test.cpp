// OptionError: libraries name their own option fields; the CLI swaps in its flag (cli/flag_names.h).
#include "imuposer/core/option_error.h"

#include <gtest/gtest.h>

#include "../cli/flag_names.h"
#include "imuposer/motion/retarget.h"

namespace imuposer {
namespace {

TEST(OptionError, NamesTheFieldAndTheFlagWhereItsPlaceholderIs) {
  const OptionError e("shard_frames", "\x1f must be positive (\x1f = 0)");
  EXPECT_STREQ(e.what(), "shard_frames must be positive (shard_frames = 0)");
  EXPECT_EQ(e.option(), "shard_frames");
  EXPECT_EQ(e.message_with("--shard-frames"), "--shard-frames must be positive (--shard-frames = 0)");
  EXPECT_EQ(cli::user_message(e), "--shard-frames must be positive (--shard-frames = 0)");
  // User text joined into the message (a path with braces) is kept as it is.
  const OptionError path("up", "clips/{}/a.bvh: cannot tell the up axis; give it (\x1f y|z)");
  EXPECT_EQ(cli::user_message(path), "clips/{}/a.bvh: cannot tell the up axis; give it (--up y|z)");
  const InputError plain("a.bvh: truncated");
  EXPECT_EQ(cli::user_message(plain), "a.bvh: truncated");
}

TEST(OptionError, LibraryMessagesSayTheFieldNotTheFlag) {
  try {
    parse_retarget_rest("sometimes");
    FAIL() << "no error";
  } catch (const OptionError& e) {
    EXPECT_STREQ(e.what(), "rest sometimes: expected auto, first-frame, zero-pose or none");
    EXPECT_EQ(cli::user_message(e), "--rest sometimes: expected auto, first-frame, zero-pose or none");
  }
  // A field without a flag is shown as the field.
  EXPECT_EQ(cli::flag_for("no_such_field"), "no_such_field");
  EXPECT_EQ(cli::flag_for("max_epochs"), "--epochs");
  EXPECT_EQ(cli::flag_for("metres_per_unit"), "--units");
}

}  // namespace
}  // namespace imuposer
