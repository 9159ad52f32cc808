// How many messages one connection may send: a token bucket (a rate and a burst), and what
// happens over it: the first message over is answered with a warning, more are dropped, and a
// connection still over the limit after kFloodSeconds is closed as flooding. A quiet second ends
// a flood; refills between bursts do not. No sockets here.
#pragma once

#include <chrono>

namespace bolyai {

class MessageRate {
public:
    using Clock = std::chrono::steady_clock;
    static constexpr double kFloodSeconds = 2;

    enum class Verdict {
        Accept,
        Warn,   // over the limit, for the first time in this flood: drop it and say so
        Drop,   // over the limit still
        Close,  // flooding
    };

    // The protocol's limit (protocol/README.md): 200 a second, in bursts of 400.
    explicit MessageRate(double per_second = 200, double burst = 400, Clock::time_point now = Clock::now())
        : per_second_(per_second), burst_(burst), tokens_(burst), last_refill_(now) {}

    Verdict admit(Clock::time_point now = Clock::now());

private:
    double per_second_, burst_, tokens_;
    Clock::time_point last_refill_, flooding_since_{}, last_rejected_{};
    bool flooding_ = false;
};

}  // namespace bolyai
