// A plain TCP connection to a server on loopback, for requests no well-behaved client sends:
// pipelined floods, HTTP/1.0, broken framing, a socket that is never read.
#pragma once

#include <chrono>
#include <string>

namespace bolyai::testing {

struct RawOptions {
    const char* source = nullptr;  // the loopback address to connect from (any of 127.0.0.0/8)
    int receive_buffer = 0;        // bytes of kernel receive buffer; 0: the default
};

class RawConnection {
public:
    explicit RawConnection(int port, RawOptions options = {});
    ~RawConnection();
    RawConnection(const RawConnection&) = delete;
    RawConnection& operator=(const RawConnection&) = delete;

    bool connected() const { return fd_ >= 0; }
    // Writes as much of bytes as the peer takes within timeout_ms; the number written.
    std::size_t send(const std::string& bytes, int timeout_ms = 2000);
    // Everything that arrives until the peer closes or nothing comes for quiet_ms.
    std::string receive_all(int quiet_ms = 1000);
    // Reads until `marker` has arrived (or the timeout); what was read, marker included.
    std::string receive_until(const std::string& marker, int timeout_ms = 3000);
    // Whether the peer has closed the connection (reading whatever is left on the way).
    bool closed_by_peer(int timeout_ms);

private:
    int fd_ = -1;
    bool peer_closed_ = false;
};

// The whole of a response's status line and headers, and what follows them.
struct HttpAnswer {
    std::string head, body;
    bool has_header(const std::string& name_and_value) const { return head.find(name_and_value) != std::string::npos; }
    std::string status() const { return head.size() > 12 ? head.substr(9, 3) : ""; }
};
HttpAnswer split_http_answer(const std::string& response);

// A request's bytes sent on a connection of its own, and the server's answer until it closed.
HttpAnswer raw_request(int port, const std::string& request);

}  // namespace bolyai::testing
