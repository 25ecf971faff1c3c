// The flag that sets each library option, so that an OptionError (core/option_error.h), which names
// the library's field, reaches the user naming the flag they typed.
#pragma once
#include <map>
#include <string>

#include "imuposer/core/option_error.h"

namespace imuposer::cli {

// `option`: an OptionError::option(); returns it unchanged when no flag sets it.
inline std::string flag_for(const std::string& option) {
  static const std::map<std::string, std::string> flags = {
      {"asf", "--asf"},
      {"batch_size", "--batch-size"},
      {"lr", "--lr"},
      {"lr_schedule", "--lr-schedule"},
      {"map", "--map"},
      {"max_epochs", "--epochs"},
      {"metres_per_unit", "--units"},
      {"model", "--model"},
      {"out", "--out"},
      {"out_dir", "--out"},
      {"rest", "--rest"},
      {"shard", "--shard"},
      {"shard_frames", "--shard-frames"},
      {"up", "--up"},
      {"val_fraction", "--val-fraction"},
      {"val_subjects", "--val-subjects"},
      {"heading", "--heading"},
      {"heading_error_deg", "--heading-error"},
      {"finetune", "--finetune"},
      {"translation", "--translation"},
      {"device_bone_weight", "--device-bone-loss"},
      {"joint_position_weight", "--joint-loss"},
      {"refine_weights", "--refine-smoothing"},
      {"method", "--method"},
      {"world_size", "--world-size"},
      {"rank", "--rank"},
      {"master", "--master"},
      {"difference", "--difference"},
  };
  const auto it = flags.find(option);
  return it == flags.end() ? option : it->second;
}

// What the CLI prints for an input error: an OptionError with the flag in place of the field.
inline std::string user_message(const InputError& e) {
  if (const auto* o = dynamic_cast<const OptionError*>(&e)) return o->message_with(flag_for(o->option()));
  return e.what();
}

}  // namespace imuposer::cli
