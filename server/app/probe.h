// `bolyai probe`: the light path of one pixel as JSON (render/probe.h).
#pragma once

#include <CLI/CLI.hpp>

namespace bolyai {

// The probe subcommand; its exit code goes to exit_code.
void add_probe(CLI::App& app, int& exit_code);

}  // namespace bolyai
