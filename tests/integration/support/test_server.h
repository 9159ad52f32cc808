// `bolyai serve` for a test: a process of its own on a free loopback port, the repository's
// scenes, and a small client folder of its own (beside it a file no request may reach).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench/server_process.h"

namespace bolyai::testing {

class TestServer {
public:
    // extra: more `serve` arguments; the stream is limited to 320x240 unless they give --max-width
    // (and --max-height).
    explicit TestServer(std::vector<std::string> extra = {});
    ~TestServer();
    TestServer(const TestServer&) = delete;
    TestServer& operator=(const TestServer&) = delete;

    int port() const { return port_; }
    bool alive() const { return process_->alive(); }
    long resident_kib() const { return process_->resident_kib(); }
    double cpu_seconds() const { return process_->cpu_seconds(); }
    // SIGTERM; the seconds until the process had exited (a negative number if it had not after `within`).
    double stop(double within) { return process_->stop(within); }
    // The name of the file beside the client folder that must stay out of reach.
    std::string secret_name() const { return secret_.filename().string(); }
    // The client's script, /assets/app.js: large enough (64 KiB) that answers to it fill buffers.
    static constexpr std::size_t kScriptBytes = 64 * 1024;

private:
    std::vector<std::string> arguments(std::vector<std::string> extra) const;

    int port_;
    std::filesystem::path web_, secret_;
    std::unique_ptr<ServerProcess> process_;
};

}  // namespace bolyai::testing
