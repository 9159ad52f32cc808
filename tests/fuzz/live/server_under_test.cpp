#include "server_under_test.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>
#include <thread>

#include "bench/http_client.h"
#include "bench/server_process.h"

namespace bolyai::live {
namespace {

int count_entries(const std::string& dir) {
    DIR* listing = opendir(dir.c_str());
    if (!listing) return -1;
    int count = 0;
    while (dirent* entry = readdir(listing))
        if (std::strcmp(entry->d_name, ".") != 0 && std::strcmp(entry->d_name, "..") != 0) ++count;
    closedir(listing);
    return count;
}

// Where a report begins: each sanitizer's first line, and how an uncaught exception or a failed
// assertion ends a process.
constexpr const char* kReportMarkers[] = {
    "ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:", "WARNING: AddressSanitizer",
    "terminate called",        "Assertion `",          "ThreadSanitizer",
};

}  // namespace

ProcessFigures figures_of(pid_t pid) {
    ProcessFigures figures;
    const std::string proc = "/proc/" + std::to_string(pid);
    std::ifstream status(proc + "/status");
    for (std::string line; std::getline(status, line);) {
        if (line.rfind("VmRSS:", 0) == 0) figures.resident_kib = std::stol(line.substr(6));
        if (line.rfind("Threads:", 0) == 0) figures.threads = std::stoi(line.substr(8));
    }
    figures.open_fds = count_entries(proc + "/fd");
    return figures;
}

ServerUnderTest::ServerUnderTest(const std::string& binary, std::vector<std::string> arguments, const std::string& log,
                                 double ready_seconds)
    : port_(free_loopback_port()), log_(log) {
    std::vector<std::string> args = {binary, "serve", "--port", std::to_string(port_)};
    args.insert(args.end(), arguments.begin(), arguments.end());
    pid_ = fork();
    if (pid_ == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);  // no server outlives a run that crashed
        int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (out < 0 || dup2(out, 1) < 0 || dup2(out, 2) < 0) _exit(126);
        // The first report ends the server, with its stack in the log for the fuzzer to show
        // (UndefinedBehaviorSanitizer's after ubsan.supp has had its say); leaks are looked for
        // at exit; freed memory is held back only a little, so that resident memory says what the
        // server keeps rather than what AddressSanitizer's quarantine holds.
        setenv("ASAN_OPTIONS", "halt_on_error=1:detect_leaks=1:quarantine_size_mb=32", 0);
        setenv("UBSAN_OPTIONS", "halt_on_error=1:print_stacktrace=1:suppressions=" BOLYAI_LIVE_DIR "/ubsan.supp", 0);
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        std::perror(argv[0]);
        _exit(127);
    }
    auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(ready_seconds);
    while (std::chrono::steady_clock::now() < deadline && alive()) {
        if (!http_get(port_, "/healthz").empty()) {
            ready_ = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
}

ServerUnderTest::~ServerUnderTest() {
    if (!ended_) stop(5);
}

bool ServerUnderTest::alive() {
    if (ended_) return false;
    if (waitpid(pid_, &status_, WNOHANG) == pid_) ended_ = true;
    return !ended_;
}

std::string ServerUnderTest::how_it_ended() const {
    if (!ended_) return "still running";
    if (WIFEXITED(status_)) return "exit " + std::to_string(WEXITSTATUS(status_));
    if (WIFSIGNALED(status_)) return std::string("killed by SIG") + sigabbrev_np(WTERMSIG(status_));
    return "ended (status " + std::to_string(status_) + ")";
}

std::vector<std::string> ServerUnderTest::reports() const {
    constexpr int kLinesKept = 80;
    std::ifstream in(log_);
    std::vector<std::string> found;
    int lines = 0;
    for (std::string line; std::getline(in, line);) {
        bool starts = false;
        for (const char* marker : kReportMarkers) starts = starts || line.find(marker) != std::string::npos;
        if (starts) {
            found.emplace_back();
            lines = 0;
        }
        if (!found.empty() && lines++ < kLinesKept) found.back() += line + "\n";
    }
    return found;
}

std::optional<std::string> ServerUnderTest::first_report() const {
    auto all = reports();
    if (all.empty()) return std::nullopt;
    return all.front();
}

std::string ServerUnderTest::log_tail(int lines) const {
    std::ifstream in(log_);
    std::deque<std::string> last;
    for (std::string line; std::getline(in, line);) {
        last.push_back(line);
        if (int(last.size()) > lines) last.pop_front();
    }
    std::string tail;
    for (auto& line : last) tail += line + "\n";
    return tail;
}

double ServerUnderTest::stop(double grace_seconds) {
    auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    if (!alive()) return 0;
    kill(pid_, SIGTERM);
    while (alive() && elapsed() < grace_seconds) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (alive()) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status_, 0);
        ended_ = true;
    }
    return elapsed();
}

}  // namespace bolyai::live
