// A subcommand of the bolyai executable: its options, which CLI11 fills in as it parses the
// command line, and what it then does.
#pragma once

#include <cstdio>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace bolyai {

struct Command {
    CLI::App* options;
    std::function<int()> run;  // returns the process's exit code
};

// What a command returns where it cannot go on: the error on stderr, then its exit code.
inline int failure(const std::string& error, int exit_code) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return exit_code;
}

}  // namespace bolyai
