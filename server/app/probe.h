// `bolyai probe`: the light path of one pixel as JSON (render/probe.h).
#pragma once

#include <CLI/CLI.hpp>

#include "app/command.h"

namespace bolyai {

Command add_probe(CLI::App& app);

}  // namespace bolyai
