// bolyai: one executable, one subcommand per job.
#include <CLI/CLI.hpp>

#include "app/commands.h"

int main(int argc, char** argv) {
    CLI::App app{"Bolyai: a streaming ray tracer for non-Euclidean spaces"};
    app.require_subcommand(1);
    const std::vector<bolyai::Command> commands = bolyai::add_commands(app);
    CLI11_PARSE(app, argc, argv);
    return bolyai::run_chosen(commands);
}
