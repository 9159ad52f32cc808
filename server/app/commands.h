// The subcommands of the bolyai executable.
#pragma once

#include <vector>

#include <CLI/CLI.hpp>

#include "app/command.h"

namespace bolyai {

std::vector<Command> add_commands(CLI::App& app);

// Runs the subcommand the parsed command line chose and returns its exit code (0 if it chose none).
int run_chosen(const std::vector<Command>& commands);

}  // namespace bolyai
