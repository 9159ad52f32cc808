// The subcommands of the bolyai executable.
#pragma once

#include <CLI/CLI.hpp>

namespace bolyai {

void add_commands(CLI::App& app);
// What the subcommand that ran asks the process to exit with.
int exit_code();

}  // namespace bolyai
