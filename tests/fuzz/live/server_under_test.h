// The `bolyai serve` a live run tests: started as a process of its own with its output in a log
// (where the sanitizers write their reports), watched through /proc, stopped at the end the way a
// container stop does it (SIGTERM, then SIGKILL).
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace bolyai::live {

// What /proc says about a process at one moment.
struct ProcessFigures {
    long resident_kib = -1;
    int open_fds = -1;
    int threads = -1;
};
ProcessFigures figures_of(pid_t pid);

class ServerUnderTest {
public:
    // Runs `binary serve --port <port> arguments...`, output to log, and waits (up to
    // ready_seconds) until /healthz answers. Sanitizer options are set for the child unless the
    // environment already has them.
    ServerUnderTest(const std::string& binary, std::vector<std::string> arguments, const std::string& log,
                    double ready_seconds = 60);
    ~ServerUnderTest();
    ServerUnderTest(const ServerUnderTest&) = delete;
    ServerUnderTest& operator=(const ServerUnderTest&) = delete;

    bool ready() const { return ready_; }
    int port() const { return port_; }
    pid_t pid() const { return pid_; }
    const std::string& log_path() const { return log_; }
    bool alive();
    // How the process ended ("exit 0", "killed by SIGABRT"), once it has.
    std::string how_it_ended() const;
    int exit_status() const { return status_; }
    ProcessFigures figures() const { return figures_of(pid_); }

    // The sanitizer reports and fatal errors in the log so far, in order, each with the lines
    // that follow it (the last may still be being written).
    std::vector<std::string> reports() const;
    std::optional<std::string> first_report() const;
    // The last lines of the log.
    std::string log_tail(int lines) const;

    // SIGTERM, then SIGKILL after grace_seconds; returns the seconds it took to end.
    double stop(double grace_seconds = 20);

private:
    pid_t pid_ = -1;
    int port_ = 0;
    std::string log_;
    bool ready_ = false;
    bool ended_ = false;
    int status_ = 0;
};

}  // namespace bolyai::live
