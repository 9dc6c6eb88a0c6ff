#pragma once
#include <optional>

#include <CLI/CLI.hpp>

namespace flatchute {

//! What every flatchute program exits with after a bad command line (as after a bad config): 2.
constexpr int bad_command_line = 2;

//! Parses the command line. Returns nothing to go on, or the status to exit with: 0 after --help or
//! --version, bad_command_line after an unknown option or a bad value (CLI11's message printed; its
//! own codes, 109 for an unknown option among them, are not ours to document).
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : bad_command_line;
  }
}

}  // namespace flatchute
