// `bolyai serve`: its options, and the composition root that builds the server from its parts.
#pragma once

#include <CLI/CLI.hpp>

#include "app/command.h"
#include "net/server_config.h"

namespace bolyai {

Command add_serve(CLI::App& app);

// Runs until SIGINT or SIGTERM; returns the process exit code. Prints the URL once listening.
int run_server(const ServerConfig& config);

}  // namespace bolyai
