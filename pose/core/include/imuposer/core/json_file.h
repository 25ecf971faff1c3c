// Reading a JSON file with errors that name it (the pose library and the programs).
#pragma once
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>

#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"

namespace imuposer {

// `kind` names what the file should be in the "cannot open" error ("joint map", "noise model").
inline nlohmann::json read_json_file(const std::string& path, const std::string& kind) {
  const std::string text = read_text_file(path, kind);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
}

}  // namespace imuposer
