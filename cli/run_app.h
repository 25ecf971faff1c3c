// Parses and runs a CLI11 app with the project's exit codes: 0 success; 1 bad input or failed
// processing (one line on stderr naming the input); CLI11's own codes (≥ 100) for usage errors.
#pragma once
#include <CLI/CLI.hpp>

#include <iostream>

#include "imuposer/pose/error.h"

namespace imuposer::cli {

inline int run_app(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const imuposer::InputError& e) {
    std::cerr << "imuposer: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "imuposer: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace imuposer::cli
