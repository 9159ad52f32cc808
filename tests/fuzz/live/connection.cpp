#include "connection.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>

#include "bench/ws_frame.h"

namespace bolyai::live {
namespace {

// What one connection may queue unsent before further bytes are dropped: the fuzzer's own
// memory must stay small whatever the server stops reading.
constexpr std::size_t kMaxUnsentBytes = 8u << 20;
// Read at most this much per ready event, so that one busy socket does not starve the others.
constexpr std::size_t kMaxReadPerRound = 1u << 20;

std::atomic<std::uint32_t> g_mask_seed{0x9e3779b9u};

}  // namespace

int Message::close_code() const {
    return opcode == 8 && data.size() >= 2 ? (std::uint8_t(data[0]) << 8) | std::uint8_t(data[1]) : 0;
}

Connection::Connection(int port, const std::string& source, int receive_buffer)
    : mask_state_(g_mask_seed.fetch_add(0x6d2b79f5u)) {
    fd_ = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) {
        phase_ = Phase::Closed;
        return;
    }
    int no_delay = 1;
    setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &no_delay, sizeof no_delay);
    if (receive_buffer > 0) setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    sockaddr_in local{};
    local.sin_family = AF_INET;
    if (inet_pton(AF_INET, source.c_str(), &local.sin_addr) != 1 ||
        bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) {
        close();
        return;
    }
    sockaddr_in server{};
    server.sin_family = AF_INET;
    server.sin_port = htons(std::uint16_t(port));
    server.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd_, reinterpret_cast<sockaddr*>(&server), sizeof server) == 0)
        connecting_ = false;
    else if (errno != EINPROGRESS)
        close();
}

Connection::~Connection() { close(); }

void Connection::send_raw(std::string_view bytes) {
    if (closed() || write_shut_ || peer_gone_) return;
    if (bytes_unsent() + bytes.size() > kMaxUnsentBytes) return;
    if (out_sent_ > 0 && out_sent_ == out_.size()) {
        out_.clear();
        out_sent_ = 0;
    }
    out_.append(bytes);
    flush();
}

void Connection::request_upgrade(const std::string& path, const std::string& extra_headers) {
    if (phase_ != Phase::Http) return;
    send_raw("GET " + path +
             " HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
             "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n" +
             extra_headers + "\r\n");
    if (phase_ == Phase::Http) phase_ = Phase::Upgrading;
}

std::string Connection::frame_bytes(int opcode, std::string_view payload, const FrameOptions& options) {
    const auto first_byte = std::uint8_t((options.fin ? 0x80 : 0) | ((options.rsv & 7) << 4) | (opcode & 0x0f));
    std::uint8_t mask[4];
    if (options.masked) {
        // xorshift32: masks need not be secret here, only varied.
        mask_state_ ^= mask_state_ << 13;
        mask_state_ ^= mask_state_ >> 17;
        mask_state_ ^= mask_state_ << 5;
        for (int i = 0; i < 4; ++i) mask[i] = std::uint8_t(mask_state_ >> (8 * i));
    }
    std::string frame = encode_ws_frame(first_byte, payload, options.masked ? mask : nullptr);
    if (options.truncate_to < frame.size()) frame.resize(options.truncate_to);
    return frame;
}

void Connection::send_frame(int opcode, std::string_view payload, const FrameOptions& options, bool immediately) {
    if (closed()) return;
    std::string frame = frame_bytes(opcode, payload, options);
    if (phase_ == Phase::Upgrading && !immediately)
        waiting_for_upgrade_.push_back(std::move(frame));
    else
        send_raw(frame);
}

void Connection::shutdown_write() {
    if (closed() || write_shut_) return;
    write_shut_ = true;
    ::shutdown(fd_, SHUT_WR);
}

void Connection::close(bool reset) {
    if (fd_ >= 0) {
        if (reset) {
            linger abort_on_close{1, 0};
            setsockopt(fd_, SOL_SOCKET, SO_LINGER, &abort_on_close, sizeof abort_on_close);
        }
        ::close(fd_);
    }
    fd_ = -1;
    phase_ = Phase::Closed;
}

std::vector<Message> Connection::take_messages() {
    std::vector<Message> taken;
    taken.swap(messages_);
    return taken;
}

pollfd Connection::poll_entry() const {
    short events = 0;
    if (!closed()) {
        if (reading_) events |= POLLIN;
        if (connecting_ || bytes_unsent() > 0) events |= POLLOUT;
    }
    return pollfd{closed() ? -1 : fd_, events, 0};
}

void Connection::on_ready(short revents) {
    if (closed()) return;
    if (connecting_ && (revents & (POLLOUT | POLLERR | POLLHUP))) {
        int error = 0;
        socklen_t length = sizeof error;
        getsockopt(fd_, SOL_SOCKET, SO_ERROR, &error, &length);
        if (error != 0) return close();
        connecting_ = false;
    }
    if (revents & POLLOUT) flush();
    if (!closed() && (peer_gone_ || (reading_ && (revents & (POLLIN | POLLHUP | POLLERR))))) read_available();
}

void Connection::flush() {
    while (!closed() && !connecting_ && out_sent_ < out_.size()) {
        ssize_t n = ::send(fd_, out_.data() + out_sent_, out_.size() - out_sent_, MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n > 0) {
            out_sent_ += std::size_t(n);
        } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
            return;
        } else {
            // The server closed or reset: what it sent before is still read (read_available
            // closes the socket then). Not read from here: reading answers pings, which writes.
            peer_gone_ = true;
            return;
        }
    }
}

void Connection::read_available() {
    char buffer[65536];
    std::size_t read_now = 0;
    while (!closed() && read_now < kMaxReadPerRound) {
        ssize_t n = ::recv(fd_, buffer, sizeof buffer, MSG_DONTWAIT);
        if (n > 0) {
            read_now += std::size_t(n);
            bytes_received_ += std::size_t(n);
            // Plain HTTP answers are only counted: a pipelined fuzz request can bring megabytes.
            if (phase_ != Phase::Http) in_.append(buffer, std::size_t(n));
        } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
            break;
        } else {
            if (phase_ == Phase::Upgrading) parse_handshake();
            if (phase_ == Phase::Open) parse_frames();
            return close();
        }
    }
    if (phase_ == Phase::Upgrading) parse_handshake();
    if (phase_ == Phase::Open) parse_frames();
    if (peer_gone_) close();
}

void Connection::parse_handshake() {
    std::size_t end = in_.find("\r\n\r\n");
    if (end == std::string::npos) return;
    // "HTTP/1.1 101 Switching Protocols"
    if (in_.size() > 12) upgrade_status_ = std::atoi(in_.c_str() + 9);
    if (upgrade_status_ != 101) {
        phase_ = Phase::Http;
        in_.clear();
        waiting_for_upgrade_.clear();
        return;
    }
    in_.erase(0, end + 4);
    phase_ = Phase::Open;
    for (auto& frame : waiting_for_upgrade_) send_raw(frame);
    waiting_for_upgrade_.clear();
}

void Connection::parse_frames() {
    std::size_t at = 0;
    for (;;) {
        if (in_.size() - at < 2) break;
        auto byte = [&](std::size_t i) { return std::uint8_t(in_[at + i]); };
        const bool fin = byte(0) & 0x80;
        const int opcode = byte(0) & 0x0f;
        std::uint64_t length = byte(1) & 0x7f;
        std::size_t header = 2;
        if (length == 126) {
            if (in_.size() - at < 4) break;
            length = (std::uint64_t(byte(2)) << 8) | byte(3);
            header = 4;
        } else if (length == 127) {
            if (in_.size() - at < 10) break;
            length = 0;
            for (int i = 0; i < 8; ++i) length = (length << 8) | byte(2 + i);
            header = 10;
        }
        if (in_.size() - at - header < length) break;
        std::string payload = in_.substr(at + header, length);
        at += header + length;
        if (opcode == 9) {
            if (answer_pings_) send_frame(10, payload);
        } else if (opcode == 10) {
        } else if (opcode == 8) {
            Message close_message{8, std::move(payload)};
            close_code_ = close_message.close_code();
            if (close_code_ == 0) close_code_ = 1005;  // "no status received" (RFC 6455 7.4.1)
            if (answer_close_) send_frame(8, close_message.data.substr(0, 2));
            messages_.push_back(std::move(close_message));
        } else if (opcode == 0) {
            fragments_ += payload;
            if (fin) {
                messages_.push_back(Message{fragments_opcode_, std::move(fragments_)});
                fragments_.clear();
            }
        } else if (!fin) {
            fragments_opcode_ = opcode;
            fragments_ = std::move(payload);
        } else {
            messages_.push_back(Message{opcode, std::move(payload)});
        }
    }
    in_.erase(0, at);
}

void pump(const std::vector<Connection*>& connections, int timeout_ms) {
    std::vector<pollfd> entries;
    entries.reserve(connections.size());
    for (const Connection* connection : connections) entries.push_back(connection->poll_entry());
    if (poll(entries.data(), entries.size(), timeout_ms) <= 0) return;
    for (std::size_t i = 0; i < connections.size(); ++i)
        if (entries[i].revents) connections[i]->on_ready(entries[i].revents);
}

}  // namespace bolyai::live
