// Parses and runs a CLI11 app with the project's exit codes: 0 success; 1 bad input or failed
// processing (one line on stderr naming the input); 2 usage errors (unknown command or flag, a
// missing or malformed argument: CLI11's parse errors). Library errors about an option name the flag.
#pragma once
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "flag_names.h"
#include "imuposer/core/error.h"
#include "imuposer/core/printable_text.h"
#include "imuposer/core/text_file.h"

namespace imuposer::cli {

// The top-level command in argv[1] when it is not one of `app`'s subcommands: "imuposer: error:
// unknown command 'X' (see imuposer --help)", exit 2. CLI11 would say "A subcommand is required".
inline int refuse_unknown_command(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return 0;
  const std::string name = argv[1];
  if (!app.get_subcommands([&](const CLI::App* s) { return s->check_name(name); }).empty()) return 0;
  std::cerr << "imuposer: error: unknown command '" << argv[1] << "' (see imuposer --help)\n";
  return 2;
}

// `message` on one line, safe for the terminal (printable_text: a path holding a newline must not split the
// error, an ESC from a file must not drive the terminal).
inline std::string one_line(const std::string& message) {
  return imuposer::printable_text(message);
}

// When an argument names the standard output (`--out /dev/stdout`), the program's own messages go to
// stderr instead, so that the output is all that stdout carries.
inline void keep_stdout_for_output(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const std::size_t eq = a.rfind('=');
    if (own_descriptor(a) == 1 || (eq != std::string::npos && own_descriptor(a.substr(eq + 1)) == 1)) {
      std::cout.rdbuf(std::cerr.rdbuf());
      return;
    }
  }
}

// 0 when everything the command printed reached the standard output; else 1 with a line on stderr
// (`> full-disk/file`, `> /dev/full`: a cut-off JSON must not pass for a result).
inline int stdout_written() {
  std::cout.flush();
  errno = 0;
  if (std::cout.good() && std::fflush(stdout) == 0 && !std::ferror(stdout)) return 0;
  std::cerr << "imuposer: error: cannot write the standard output" << (errno ? std::string(" (") + std::strerror(errno) + ")" : "") << "\n";
  return 1;
}

// `--out ""` (or `--out=`): a usage error for every command, before any work.
inline int refuse_empty_out(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out=" || (a == "--out" && i + 1 < argc && argv[i + 1][0] == '\0')) {
      std::cerr << "imuposer: error: --out: an empty path (give a file or folder name) (see --help)\n";
      return 2;
    }
  }
  return 0;
}

inline int run_app(CLI::App& app, int argc, char** argv) {
  if (const int rc = refuse_unknown_command(app, argc, argv)) return rc;
  if (const int rc = refuse_empty_out(argc, argv)) return rc;
  keep_stdout_for_output(argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command's own result code (imgdiff: 1 different, 2 unreadable)
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {  // --help, --version
      app.exit(e);
      return stdout_written();
    }
    std::cerr << "imuposer: error: " << one_line(e.what()) << " (see --help)\n";
    return 2;
  } catch (const imuposer::InputError& e) {
    std::cerr << "imuposer: error: " << one_line(user_message(e)) << "\n";
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {  // names the path and why (a loop, permissions…)
    std::cerr << "imuposer: error: " << one_line(e.what()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "imuposer: internal error: " << one_line(e.what()) << "\n";
    return 1;
  }
  return stdout_written();
}

}  // namespace imuposer::cli
