// A TCP connection to a port on loopback, for the clients of the tests and benchmarks.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>

namespace bolyai {

// The connected socket, or -1. source: the loopback address to connect from (any of
// 127.0.0.0/8), so that one process can be clients of several addresses; receive_buffer: bytes of
// kernel receive buffer (0: the default), small for a client that stops reading.
inline int connect_loopback(int port, const char* source = nullptr, int receive_buffer = 0) {
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    if (receive_buffer > 0) setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    // As browsers do for WebSockets: without it, an input sent shortly after an ack waits for
    // the server's delayed TCP acknowledgement (Nagle), 40-200 ms on Linux.
    int no_delay = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &no_delay, sizeof no_delay);
    sockaddr_in local{};
    local.sin_family = AF_INET;
    if (source && (inet_pton(AF_INET, source, &local.sin_addr) != 1 ||
                   bind(fd, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0)) {
        close(fd);
        return -1;
    }
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(std::uint16_t(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

}  // namespace bolyai
