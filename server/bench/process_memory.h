// A process's memory as Linux reports it (proc(5), /proc/PID/status), for the benchmarks.
#pragma once

#include <fstream>
#include <string>

namespace bolyai {

// A "Vm..." field of /proc/<process>/status in KiB ("VmRSS": resident now, "VmHWM": the peak
// resident); process is a pid or "self". -1 if there is no such process or field.
inline long process_status_kib(const std::string& process, const std::string& field) {
    std::ifstream status("/proc/" + process + "/status");
    const std::string key = field + ":";
    for (std::string line; std::getline(status, line);)
        if (line.rfind(key, 0) == 0) return std::stol(line.substr(key.size()));
    return -1;
}

}  // namespace bolyai
