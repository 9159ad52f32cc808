// Auto quality against a simulated link: frames of a size that follows the level, acknowledged
// when a link of a given rate has carried them (plus the client's decode), two in flight.
#include <gtest/gtest.h>

#include <algorithm>

#include "stream/adaptive_quality.h"

namespace bolyai {
namespace {

struct SimulatedLink {
    double bytes_per_second;
    double first_level_bytes = 40000;  // a 640x480 frame at full scale and quality 80
    double client_seconds = 0.002;     // decode and draw, before the ack goes
};

// Sends `frames` frames as fast as two in flight allow; the time at the end.
double stream(AdaptiveQuality& quality, const SimulatedLink& link, int frames, double now, std::uint32_t& id,
              std::vector<double>* sizes = nullptr) {
    double link_free = now;
    std::vector<std::pair<std::uint32_t, double>> in_flight;  // id, ack time
    for (int i = 0; i < frames; ++i) {
        if (in_flight.size() == 2) {  // wait for the oldest ack
            now = std::max(now, in_flight.front().second);
            quality.acked(in_flight.front().first, now);
            in_flight.erase(in_flight.begin());
        }
        double bytes = link.first_level_bytes * quality.level().relative_bytes;
        if (sizes) sizes->push_back(bytes);
        quality.sent(++id, std::size_t(bytes), now, false);
        link_free = std::max(link_free, now) + bytes / link.bytes_per_second;
        in_flight.push_back({id, link_free + link.client_seconds});
    }
    for (auto& [frame, at] : in_flight) quality.acked(frame, now = std::max(now, at));
    return now;
}

TEST(AdaptiveQuality, FitsASlowLinkAndReturnsToTheDefaultsOnAFastOne) {
    AdaptiveQuality quality(30);
    std::uint32_t id = 0;
    EXPECT_EQ(quality.level().scale, 1);
    EXPECT_EQ(quality.level().jpeg_quality, 80);
    const SimulatedLink slow{250000};  // 2 Mbit/s
    std::vector<double> sizes;
    double now = stream(quality, slow, 200, 0, id, &sizes);
    EXPECT_LT(quality.level().scale, 1);
    EXPECT_LT(quality.level().jpeg_quality, 80);
    // The last frames fit the link at the target rate, with the headroom.
    double recent = 0;
    for (std::size_t i = sizes.size() - 30; i < sizes.size(); ++i) recent += sizes[i];
    EXPECT_LE(recent, AdaptiveQuality::kHeadroom * slow.bytes_per_second * 1.0001) << "30 frames, one second's worth";
    // The link measure is the link's rate, or a little less (the client's decode in an interval).
    EXPECT_LE(quality.link_bytes_per_second(), slow.bytes_per_second * 1.0001);
    EXPECT_GT(quality.link_bytes_per_second(), slow.bytes_per_second * 0.5);
    EXPECT_LT(quality.final_jpeg_quality(), 100) << "a full-quality final frame would take seconds";

    stream(quality, SimulatedLink{50e6}, 200, now + 1, id);
    EXPECT_EQ(quality.level().scale, 1);
    EXPECT_EQ(quality.level().jpeg_quality, 80);
    EXPECT_EQ(quality.final_jpeg_quality(), 100);
}

TEST(AdaptiveQuality, KeepsItsLevelUntilItHasMeasured) {
    AdaptiveQuality quality;
    quality.sent(1, 500000, 0, false);
    EXPECT_EQ(quality.level().scale, 1) << "no ack yet";
    EXPECT_EQ(quality.link_bytes_per_second(), 0);
    EXPECT_EQ(quality.final_jpeg_quality(), 100);
    // An ack of a later frame covers the earlier ones, which give no sample of their own.
    quality.sent(2, 1000, 0.01, false);
    quality.acked(2, 1.01);
    EXPECT_NEAR(quality.link_bytes_per_second(), 1000, 1e-6);
}

}  // namespace
}  // namespace bolyai
