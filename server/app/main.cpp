// bolyai: one executable, one subcommand per job.
#include <CLI/CLI.hpp>

#include "app/commands.h"

int main(int argc, char** argv) {
    CLI::App app{"Bolyai: a streaming ray tracer for non-Euclidean spaces"};
    app.require_subcommand(1);
    bolyai::add_commands(app);
    CLI11_PARSE(app, argc, argv);
    return bolyai::exit_code();
}
