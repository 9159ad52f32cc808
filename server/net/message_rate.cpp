#include "net/message_rate.h"

#include <algorithm>

namespace bolyai {

MessageRate::Verdict MessageRate::admit(Clock::time_point now) {
    auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
    tokens_ = std::min(burst_, tokens_ + seconds(now - last_refill_) * per_second_);
    last_refill_ = now;
    if (flooding_ && seconds(now - last_rejected_) > 1) flooding_ = false;
    if (tokens_ >= 1) {
        tokens_ -= 1;
        return Verdict::Accept;
    }
    last_rejected_ = now;
    if (!flooding_) {
        flooding_ = true;
        flooding_since_ = now;
        return Verdict::Warn;
    }
    return seconds(now - flooding_since_) > kFloodSeconds ? Verdict::Close : Verdict::Drop;
}

}  // namespace bolyai
