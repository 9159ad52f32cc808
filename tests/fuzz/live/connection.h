// One client connection of the live fuzzer and the soak, driven by a poll loop, never blocking:
// plain TCP from a chosen loopback address, then whatever bytes the caller decides on. A
// WebSocket upgrade and frames are offered ready-made, but each frame can also be sent wrong
// (unmasked, reserved bits, a false length, cut short), because hostile clients do that.
#pragma once

#include <poll.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace bolyai::live {

using Clock = std::chrono::steady_clock;

enum class Phase {
    Http,       // plain HTTP (or nothing yet): what comes back is counted, not parsed
    Upgrading,  // the upgrade request is sent; frames asked for wait for the 101
    Open,       // a WebSocket: the server's frames are parsed into messages
    Closed,     // by either side
};

struct Message {
    int opcode = 0;  // 1 text, 2 binary, 8 close (pings are answered inside, pongs dropped)
    std::string data;
    int close_code() const;
};

struct FrameOptions {
    bool fin = true;
    bool masked = true;  // clients must mask (RFC 6455 5.1); false sends a frame the server must refuse
    int rsv = 0;         // bits 4-6 of the first byte; nonzero without an extension is a protocol error
    // Cut the frame after this many bytes (a frame that never completes), or send it whole.
    std::size_t truncate_to = std::string::npos;
};

class Connection {
public:
    // Connects from source (any of 127.0.0.0/8, so that a run can be many addresses) to the
    // server. receive_buffer > 0 shrinks the socket's receive buffer (a slow reader fills fast).
    Connection(int port, const std::string& source, int receive_buffer = 0);
    ~Connection();
    Connection(const Connection&) = delete;
    Connection& operator=(const Connection&) = delete;

    // Queues bytes as they are; sent as the socket takes them.
    void send_raw(std::string_view bytes);
    // The upgrade request for path (with extra header lines, each ending in \r\n).
    void request_upgrade(const std::string& path, const std::string& extra_headers = "");
    // A frame; while the upgrade is pending it waits for the 101, unless immediately (then it
    // follows the request at once, as a client that does not wait for the answer sends it).
    void send_frame(int opcode, std::string_view payload, const FrameOptions& options = {}, bool immediately = false);
    void send_text(std::string_view text) { send_frame(1, text); }

    // Stops reading (the server's output queues up in the kernel, then in the server), or
    // starts again.
    void set_reading(bool reading) { reading_ = reading; }
    bool reading() const { return reading_; }
    // Answers the server's pings (on by default; off, the server's idle timeout should act).
    void set_answer_pings(bool answer) { answer_pings_ = answer; }
    // Echoes the server's close frame (on by default; off, the server must not wait for ever).
    void set_answer_close(bool answer) { answer_close_ = answer; }

    // Our side is done writing (FIN) but keeps reading: a half-closed socket.
    void shutdown_write();
    // Closes the socket; reset: with an RST instead of a FIN (SO_LINGER 0), as a crashed client.
    void close(bool reset = false);

    Phase phase() const { return phase_; }
    bool closed() const { return phase_ == Phase::Closed; }
    // The HTTP status of the upgrade answer (0 until one came).
    int upgrade_status() const { return upgrade_status_; }
    // The code of the server's close frame (0 if none came, e.g. when the connection was dropped).
    int close_code() const { return close_code_; }
    std::size_t bytes_received() const { return bytes_received_; }
    std::size_t bytes_unsent() const { return out_.size() - out_sent_; }
    Clock::time_point opened_at() const { return opened_at_; }

    // Messages parsed since the last call.
    std::vector<Message> take_messages();

    // The poll loop's part: what to wait for, and what to do when the socket is ready.
    pollfd poll_entry() const;
    void on_ready(short revents);

private:
    void flush();
    void read_available();
    void parse_handshake();
    void parse_frames();
    std::string frame_bytes(int opcode, std::string_view payload, const FrameOptions& options);

    int fd_ = -1;
    Phase phase_ = Phase::Http;
    bool connecting_ = true, reading_ = true, answer_pings_ = true, answer_close_ = true, write_shut_ = false;
    bool peer_gone_ = false;  // a write failed: the server closed or reset the connection
    int upgrade_status_ = 0, close_code_ = 0;
    std::string out_;  // queued bytes; out_sent_ of them written
    std::size_t out_sent_ = 0;
    std::string in_;   // received, not yet parsed
    std::vector<std::string> waiting_for_upgrade_;
    std::string fragments_;  // of a message the server sent in pieces
    int fragments_opcode_ = 0;
    std::vector<Message> messages_;
    std::size_t bytes_received_ = 0;
    std::uint32_t mask_state_;
    Clock::time_point opened_at_ = Clock::now();
};

// One round of the poll loop over the given connections: waits up to timeout_ms for any of
// them, then lets each ready one read and write.
void pump(const std::vector<Connection*>& connections, int timeout_ms);

}  // namespace bolyai::live
