#include "support/raw_connection.h"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

#include "bench/loopback_socket.h"

namespace bolyai::testing {

RawConnection::RawConnection(int port, RawOptions options)
    : fd_(connect_loopback(port, options.source, options.receive_buffer)) {}

RawConnection::~RawConnection() {
    if (fd_ >= 0) ::close(fd_);
}

std::size_t RawConnection::send(const std::string& bytes, int timeout_ms) {
    std::size_t sent = 0;
    auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (fd_ >= 0 && sent < bytes.size() && std::chrono::steady_clock::now() < deadline) {
        pollfd p{fd_, POLLOUT, 0};
        if (poll(&p, 1, 50) <= 0) continue;
        if (p.revents & (POLLERR | POLLHUP)) break;
        ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) continue;
        if (n <= 0) break;
        sent += std::size_t(n);
    }
    return sent;
}

std::string RawConnection::receive_all(int quiet_ms) {
    std::string received;
    char buffer[16384];
    while (fd_ >= 0 && !peer_closed_) {
        pollfd p{fd_, POLLIN, 0};
        if (poll(&p, 1, quiet_ms) <= 0) break;
        ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
        if (n <= 0) {
            peer_closed_ = true;
            break;
        }
        received.append(buffer, std::size_t(n));
    }
    return received;
}

std::string RawConnection::receive_until(const std::string& marker, int timeout_ms) {
    std::string received;
    char c;
    auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (fd_ >= 0 && !peer_closed_ && received.find(marker) == std::string::npos) {
        int left = int(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count());
        pollfd p{fd_, POLLIN, 0};
        if (left <= 0 || poll(&p, 1, left) <= 0) break;
        if (::recv(fd_, &c, 1, 0) != 1) {
            peer_closed_ = true;
            break;
        }
        received += c;
    }
    return received;
}

bool RawConnection::closed_by_peer(int timeout_ms) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (!peer_closed_ && std::chrono::steady_clock::now() < deadline) receive_all(50);
    return peer_closed_;
}

HttpAnswer split_http_answer(const std::string& response) {
    auto end = response.find("\r\n\r\n");
    if (end == std::string::npos) return {response, ""};
    return {response.substr(0, end + 4), response.substr(end + 4)};
}

HttpAnswer raw_request(int port, const std::string& request) {
    RawConnection connection(port);
    connection.send(request);
    return split_http_answer(connection.receive_all(1500));
}

}  // namespace bolyai::testing
