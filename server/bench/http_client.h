// A plain HTTP GET over loopback for the server tests and benchmarks: the whole response, headers included.
#pragma once

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>

#include "bench/loopback_socket.h"

namespace bolyai {

// Empty if nothing listens on the port.
inline std::string http_get(int port, const std::string& path) {
    int fd = connect_loopback(port);
    if (fd < 0) return "";
    std::string request = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
    (void)!write(fd, request.data(), request.size());
    std::string response;
    char buffer[4096];
    pollfd p{fd, POLLIN, 0};
    while (poll(&p, 1, 3000) > 0) {
        ssize_t n = read(fd, buffer, sizeof buffer);
        if (n <= 0) break;
        response.append(buffer, std::size_t(n));
    }
    close(fd);
    return response;
}

}  // namespace bolyai
