// A small blocking WebSocket client (RFC 6455) for the server tests and benchmarks: real sockets, real framing,
// masked client frames, nothing the server could tell from a browser (unless a test asks for a
// frame that breaks the rules).
#pragma once

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench/loopback_socket.h"
#include "bench/ws_frame.h"

namespace bolyai {

struct WsMessage {
    int opcode;  // 1 text, 2 binary, 8 close
    std::string data;
    int close_code() const {
        return opcode == 8 && data.size() >= 2 ? (std::uint8_t(data[0]) << 8) | std::uint8_t(data[1]) : 0;
    }
};

class WsClient {
public:
    // extra_headers: whole lines ("Origin: http://x\r\n"), for the upgrade request (a Host line
    // there replaces the default one); source and receive_buffer as connect_loopback's.
    explicit WsClient(int port, const std::string& path = "/ws", const std::string& extra_headers = "",
                      const char* source = nullptr, int receive_buffer = 0) {
        fd_ = connect_loopback(port, source, receive_buffer);
        if (fd_ < 0) return;
        bool own_host = extra_headers.rfind("Host:", 0) == 0 || extra_headers.find("\nHost:") != std::string::npos;
        std::string host = own_host ? "" : "Host: 127.0.0.1:" + std::to_string(port) + "\r\n";
        std::string request = "GET " + path + " HTTP/1.1\r\n" + host +
                              "Upgrade: websocket\r\nConnection: Upgrade\r\n"
                              "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n" +
                              extra_headers + "\r\n";
        write_all(request);
        while (handshake_.find("\r\n\r\n") == std::string::npos) {
            char c;
            if (!read_exact(&c, 1, 5000)) {
                close_socket();
                return;
            }
            handshake_ += c;
        }
        if (handshake_.find(" 101 ") == std::string::npos) close_socket();
    }
    ~WsClient() { close_socket(); }
    WsClient(const WsClient&) = delete;
    WsClient& operator=(const WsClient&) = delete;

    bool connected() const { return fd_ >= 0; }
    // Reads no faster than this from now on, as a viewer on a slow link would (0: as fast as
    // bytes come). With a small receive_buffer the server soon feels it.
    void limit_reading(double bytes_per_second) {
        read_rate_ = bytes_per_second;
        next_read_ = std::chrono::steady_clock::now();
    }
    // The server's answer to the upgrade request (status line and headers).
    const std::string& handshake() const { return handshake_; }

    void send_text(const std::string& text) { send_frame(1, text); }
    void send_binary(const std::string& data) { send_frame(2, data); }
    void send_ping(const std::string& payload = "") { send_frame(9, payload); }
    // A close frame with any code at all (0: no code), valid or not.
    void send_close(int code, const std::string& reason = "") {
        std::string payload;
        if (code) payload = {char(code >> 8), char(code & 0xff)};
        send_frame(8, payload + reason);
    }
    // One frame as given; masked: as the protocol requires of clients (false breaks that rule).
    void send_frame(int opcode, const std::string& payload, bool masked = true) {
        const auto first_byte = std::uint8_t(0x80 | opcode);
        if (!masked) return write_all(encode_ws_frame(first_byte, payload, nullptr));
        std::uint8_t mask[4];
        for (auto& m : mask) m = std::uint8_t(random_());
        write_all(encode_ws_frame(first_byte, payload, mask));
    }

    // The next message, or nothing after timeout_ms (or when the connection ended).
    std::optional<WsMessage> receive(int timeout_ms = 5000) {
        for (;;) {
            unsigned char head[2];
            if (!read_exact(head, 2, timeout_ms)) return std::nullopt;
            int opcode = head[0] & 0x0f;
            std::uint64_t length = head[1] & 0x7f;
            if (length == 126) {
                unsigned char ext[2];
                if (!read_exact(ext, 2, timeout_ms)) return std::nullopt;
                length = (std::uint64_t(ext[0]) << 8) | ext[1];
            } else if (length == 127) {
                unsigned char ext[8];
                if (!read_exact(ext, 8, timeout_ms)) return std::nullopt;
                length = 0;
                for (int i = 0; i < 8; ++i) length = (length << 8) | ext[i];
            }
            std::string data(length, '\0');
            if (length && !read_exact(data.data(), length, timeout_ms)) return std::nullopt;
            if (opcode == 9) {  // ping: answer and keep waiting
                send_frame(10, data);
                continue;
            }
            if (opcode == 10) continue;
            return WsMessage{opcode, std::move(data)};
        }
    }

    // Waits for the next message of the given opcode, skipping others; nothing on timeout.
    std::optional<WsMessage> receive_kind(int opcode, int timeout_ms = 5000) {
        auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
        for (;;) {
            int left = int(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count());
            if (left <= 0) return std::nullopt;
            auto message = receive(left);
            if (!message) return std::nullopt;
            if (message->opcode == opcode || message->opcode == 8) return message;
        }
    }

private:
    void close_socket() {
        if (fd_ >= 0) ::close(fd_);
        fd_ = -1;
    }

    void write_all(const std::string& bytes) {
        std::size_t sent = 0;
        while (fd_ >= 0 && sent < bytes.size()) {
            ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
            if (n <= 0) return close_socket();
            sent += std::size_t(n);
        }
    }

    bool read_exact(void* out, std::size_t length, int timeout_ms) {
        auto* bytes = static_cast<char*>(out);
        std::size_t got = 0;
        while (got < length) {
            if (fd_ < 0) return false;
            pollfd p{fd_, POLLIN, 0};
            if (poll(&p, 1, timeout_ms) <= 0) return false;
            // Throttled, in small reads, each once the rate allows it.
            std::size_t most = read_rate_ > 0 ? std::min<std::size_t>(length - got, 4096) : length - got;
            ssize_t n = ::recv(fd_, bytes + got, most, 0);
            if (n <= 0) {
                close_socket();
                return false;
            }
            got += std::size_t(n);
            if (read_rate_ > 0) {
                // No credit for time spent waiting: a link idle a while is no faster after it.
                next_read_ = std::max(next_read_, std::chrono::steady_clock::now()) +
                             std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(double(n) / read_rate_));
                std::this_thread::sleep_until(next_read_);
            }
        }
        return true;
    }

    int fd_ = -1;
    std::string handshake_;
    double read_rate_ = 0;
    std::chrono::steady_clock::time_point next_read_;
    std::mt19937 random_{std::random_device{}()};
};

}  // namespace bolyai
