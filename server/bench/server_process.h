// `bolyai serve` in a process of its own on a free loopback port, for the server tests and the
// streaming benchmarks; stopped (SIGTERM, then SIGKILL) when this goes away.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/http_client.h"
#include "bench/process_memory.h"

namespace bolyai {

inline int free_loopback_port() {
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
    socklen_t length = sizeof address;
    getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
    int port = ntohs(address.sin_port);
    close(fd);
    return port;
}

class ServerProcess {
public:
    // Runs `binary serve --port <port> <arguments>` and waits (up to 10 s) until it answers HTTP.
    ServerProcess(const std::string& binary, int port, std::vector<std::string> arguments) : port_(port) {
        std::vector<std::string> args = {binary, "serve", "--port", std::to_string(port)};
        args.insert(args.end(), arguments.begin(), arguments.end());
        pid_ = fork();
        if (pid_ == 0) {
            prctl(PR_SET_PDEATHSIG, SIGTERM);  // no server outlives a test that crashed
            std::vector<char*> argv;
            for (auto& a : args) argv.push_back(a.data());
            argv.push_back(nullptr);
            if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) _exit(126);
            execv(argv[0], argv.data());
            _exit(127);
        }
        for (int attempt = 0; attempt < 400 && http_get(port_, "/").empty(); ++attempt)
            std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    ~ServerProcess() {
        if (stop(2) < 0 && pid_ > 0) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
    }
    ServerProcess(const ServerProcess&) = delete;
    ServerProcess& operator=(const ServerProcess&) = delete;

    int port() const { return port_; }
    // False once the process has ended, however it ended (it is reaped here, not left a zombie).
    bool alive() {
        if (pid_ <= 0) return false;
        if (waitpid(pid_, &status_, WNOHANG) == 0) return true;
        pid_ = -1;
        return false;
    }
    // The wait status of the ended process (waitpid(2)); meaningful once alive() is false.
    int status() const { return status_; }
    // SIGTERM, then waits up to `within` seconds: how long it took to exit, or -1 if it still runs.
    double stop(double within) {
        if (!alive()) return 0;
        auto start = std::chrono::steady_clock::now();
        kill(pid_, SIGTERM);
        double waited = 0;
        while (waited < within) {
            if (!alive()) return waited;
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
            waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        }
        return -1;
    }
    // CPU seconds the server has used so far (user + system).
    double cpu_seconds() const {
        std::ifstream stat("/proc/" + std::to_string(pid_) + "/stat");
        std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
        std::istringstream fields(text.substr(text.rfind(')') + 2));
        std::string skip;
        for (int i = 0; i < 11; ++i) fields >> skip;  // state .. cmajflt (fields 3 to 13 of proc(5))
        long user = 0, system = 0;
        fields >> user >> system;
        return double(user + system) / double(sysconf(_SC_CLK_TCK));
    }
    long resident_kib() const { return process_status_kib(std::to_string(pid_), "VmRSS"); }

private:
    int port_;
    pid_t pid_ = -1;
    int status_ = 0;
};

}  // namespace bolyai
