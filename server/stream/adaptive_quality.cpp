#include "stream/adaptive_quality.h"

#include <algorithm>
#include <vector>

namespace bolyai {

void AdaptiveQuality::sent(std::uint32_t frame, std::size_t bytes, double now, bool final) {
    in_flight_.push_back({frame, bytes, now, level_, final});
    if (final) return;  // of another size than moving frames: it says nothing of them
    // Smoothed, so that one busy or empty picture does not move the level alone.
    double first_level = double(bytes) / kLevels[level_].relative_bytes;
    first_level_bytes_ = first_level_bytes_ == 0 ? first_level : 0.7 * first_level_bytes_ + 0.3 * first_level;
}

void AdaptiveQuality::acked(std::uint32_t frame, double now) {
    while (!in_flight_.empty() && in_flight_.front().frame <= frame) {
        const InFlight done = in_flight_.front();
        in_flight_.pop_front();
        if (done.frame != frame) continue;  // acks are cumulative: earlier ones were drawn over
        double carried_from = std::max(done.sent_at, last_ack_at_);
        double seconds = std::max(now - carried_from, 1e-4);
        samples_.push_back({now, double(done.bytes) / seconds});
    }
    last_ack_at_ = now;
    while (!samples_.empty() && samples_.front().at < now - kWindowSeconds) samples_.pop_front();
    choose_level(now);
}

double AdaptiveQuality::link_bytes_per_second() const {
    if (samples_.empty()) return 0;
    std::vector<double> rates;
    for (const Sample& sample : samples_) rates.push_back(sample.bytes_per_second);
    auto middle = rates.begin() + rates.size() / 2;
    std::nth_element(rates.begin(), middle, rates.end());
    return *middle;
}

void AdaptiveQuality::choose_level(double) {
    double link = link_bytes_per_second();
    if (link == 0 || first_level_bytes_ == 0) return;
    double budget = kHeadroom * link / target_fps_;
    auto predicted = [&](int level) { return first_level_bytes_ * kLevels[level].relative_bytes; };
    const int levels = int(std::size(kLevels));
    // Down at once to the best level that fits; up one level at a time, with a margin.
    int fitting = levels - 1;
    for (int level = 0; level < levels; ++level)
        if (predicted(level) <= budget) {
            fitting = level;
            break;
        }
    if (fitting > level_)
        level_ = fitting;
    else if (level_ > 0 && predicted(level_ - 1) <= kStepUpMargin * budget)
        --level_;
}

int AdaptiveQuality::final_jpeg_quality() const {
    double link = link_bytes_per_second();
    if (link == 0 || first_level_bytes_ == 0) return kFinalChoices[0].jpeg_quality;
    for (const FinalChoice& choice : kFinalChoices)
        if (first_level_bytes_ * choice.relative_bytes <= link * kFinalFrameSeconds) return choice.jpeg_quality;
    return level().jpeg_quality;
}

}  // namespace bolyai
