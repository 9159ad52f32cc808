// What a viewer is sent and in which order viewers are served, without sockets: the frame
// policy's steps (stream/frame_policy.h), the fair share of render time (stream/fair_queue.h), and
// the message rate (net/message_rate.h).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "net/message_rate.h"
#include "stream/fair_queue.h"
#include "stream/frame_policy.h"

namespace bolyai {
namespace {

TEST(FramePolicy, AFreshFrameThenOneSampleAtATimeSentAtPowersOfTwoAndTheLast) {
    const FramePolicy policy{80, 100, 12};
    auto first = policy.next_step(true, 7);
    ASSERT_TRUE(first);
    EXPECT_EQ(first->first_sample, 0);
    EXPECT_EQ(first->samples, 1);
    EXPECT_TRUE(first->encode);
    std::vector<int> sent;
    int samples = 1;
    while (auto step = policy.next_step(false, samples)) {
        EXPECT_EQ(step->first_sample, samples);
        EXPECT_EQ(step->samples, 1);
        samples += step->samples;
        if (step->encode) sent.push_back(samples);
    }
    EXPECT_EQ(samples, 12);
    EXPECT_EQ(sent, (std::vector<int>{2, 4, 8, 12}));
    EXPECT_TRUE(policy.is_final(12));
    EXPECT_FALSE(policy.is_final(11));
}

TEST(FairQueue, EqualViewersTakeTurns) {
    FairQueue<std::string> queue;
    for (int viewer : {1, 2, 3}) queue.push(viewer, "frame of " + std::to_string(viewer));
    std::vector<int> order;
    for (int round = 0; round < 3; ++round) {
        for (int i = 0; i < 3; ++i) {
            auto [viewer, job] = queue.pop();
            EXPECT_EQ(job, "frame of " + std::to_string(viewer));
            order.push_back(viewer);
            queue.charge(viewer, 0.010);
            queue.push(viewer, job);
        }
    }
    EXPECT_EQ(order, (std::vector<int>{1, 2, 3, 1, 2, 3, 1, 2, 3}));
}

TEST(FairQueue, ACheapViewIsServedBetweenExpensiveOnes) {
    FairQueue<int> queue;
    constexpr int kSmall = 9;
    for (int viewer = 1; viewer <= 4; ++viewer) queue.push(viewer, 0);
    queue.push(kSmall, 0);
    // Four large views cost 100 ms a frame, the small one 2 ms; each is queued again once done.
    int small_frames = 0, large_frames = 0;
    for (int i = 0; i < 200; ++i) {
        auto [viewer, job] = queue.pop();
        queue.charge(viewer, viewer == kSmall ? 0.002 : 0.100);
        (viewer == kSmall ? small_frames : large_frames)++;
        queue.push(viewer, job);
    }
    // Equal render time: the small view gets fifty frames for each large one (in turns: all of them).
    EXPECT_GT(small_frames, 150) << "large frames " << large_frames;
}

TEST(FairQueue, AViewerBackFromIdleDoesNotBankTime) {
    FairQueue<int> queue;
    queue.push(1, 0);
    for (int i = 0; i < 10; ++i) {  // viewer 1 alone for a second
        queue.pop();
        queue.charge(1, 0.1);
        queue.push(1, 0);
    }
    queue.push(2, 0);  // viewer 2 arrives: level with 1, not a second of render time ahead of it
    std::vector<int> order;
    for (int i = 0; i < 4; ++i) {
        auto [viewer, job] = queue.pop();
        order.push_back(viewer);
        queue.charge(viewer, 0.1);
        queue.push(viewer, job);
    }
    EXPECT_EQ(order, (std::vector<int>{2, 1, 2, 1}));
}

TEST(FairQueue, AForgottenViewerLeavesNothingBehind) {
    FairQueue<int> queue;
    queue.push(1, 10);
    queue.push(2, 20);
    queue.forget(1);
    auto [viewer, job] = queue.pop();
    EXPECT_EQ(viewer, 2);
    EXPECT_EQ(job, 20);
    EXPECT_TRUE(queue.empty());
}

TEST(MessageRate, BurstThenRateThenAWarningThenClosedWhileFlooding) {
    using Verdict = MessageRate::Verdict;
    auto t0 = MessageRate::Clock::now();
    auto at = [&](double seconds) { return t0 + std::chrono::duration_cast<MessageRate::Clock::duration>(std::chrono::duration<double>(seconds)); };
    MessageRate rate(10, 5, t0);
    for (int i = 0; i < 5; ++i) EXPECT_EQ(rate.admit(t0), Verdict::Accept) << i;
    EXPECT_EQ(rate.admit(t0), Verdict::Warn);
    EXPECT_EQ(rate.admit(t0), Verdict::Drop);
    EXPECT_EQ(rate.admit(at(0.1)), Verdict::Accept) << "a tenth of a second refills one";
    // Over the limit all along for more than two seconds: flooding.
    bool closed_early = false, closed = false;
    for (double t = 0.1; t < 2.5; t += 0.01) {
        Verdict verdict = rate.admit(at(t));
        closed_early = closed_early || (verdict == Verdict::Close && t < 1.99);
        closed = closed || verdict == Verdict::Close;
    }
    EXPECT_FALSE(closed_early);
    EXPECT_TRUE(closed);
    // A quiet second ends a flood.
    MessageRate calmer(10, 5, t0);
    for (int i = 0; i < 7; ++i) calmer.admit(t0);
    EXPECT_EQ(calmer.admit(at(1.5)), Verdict::Accept);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(calmer.admit(at(1.5)), Verdict::Accept);
    EXPECT_EQ(calmer.admit(at(1.5)), Verdict::Warn) << "a new flood is warned of again";
}

}  // namespace
}  // namespace bolyai
