// A subcommand of the bolyai executable: its options, which CLI11 fills in as it parses the
// command line, and what it then does.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace bolyai {

struct Command {
    CLI::App* options;
    std::function<int()> run;  // returns the process's exit code
};

}  // namespace bolyai
