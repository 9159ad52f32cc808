// A viewer's "auto" quality (protocol `settings`): the resolution scale and JPEG quality of its
// frames, chosen so that frames fit what its link carries at the target frame rate, as VTK's and
// ParaView's image delivery do. The link is measured from the viewer's own acks: a frame's bytes
// over the time the link spent carrying it (from when it was sent, or the previous ack if that
// came later, to its ack), the median of such samples in the last second: one ack held up on
// its way or in the server's loop makes the next interval short, and the fastest sample would
// then overstate the link.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

namespace bolyai {

class AdaptiveQuality {
public:
    struct Level {
        double scale;      // of the view's width and height
        int jpeg_quality;  // of frames but the final one
        double relative_bytes;  // a frame's size against the first level's, for the same picture
    };
    // Best first. relative_bytes: scale^2 times a JPEG's size at that quality against 80, rough
    // figures: the controller measures the frames it sends, and only the ratios between levels
    // come from here.
    static constexpr Level kLevels[] = {
        {1.00, 80, 1.00}, {1.00, 70, 0.82}, {0.85, 65, 0.56}, {0.75, 60, 0.41}, {0.60, 55, 0.25},
        {0.50, 50, 0.17}, {0.40, 45, 0.105}, {0.30, 40, 0.058}, {0.25, 35, 0.038},
    };
    // The final, still frame (full-resolution chroma) at these qualities, against a moving frame
    // of the first level, rough figures as above; the best that fits the link in
    // kFinalFrameSeconds is sent.
    struct FinalChoice {
        int jpeg_quality;
        double relative_bytes;
    };
    static constexpr FinalChoice kFinalChoices[] = {{100, 6.0}, {95, 3.5}, {90, 2.3}, {80, 1.4}};
    // Frames take at most this share of the link, leaving room for the rest and for error.
    static constexpr double kHeadroom = 0.8;
    // A step up needs its predicted frames to fit this share of the budget, so that the level
    // does not swing between two neighbours.
    static constexpr double kStepUpMargin = 0.7;
    static constexpr double kFinalFrameSeconds = 0.5;
    static constexpr double kWindowSeconds = 1;

    explicit AdaptiveQuality(double target_fps = 30) : target_fps_(target_fps) {}

    // A frame was sent at `level()` (the final one at final_jpeg_quality()).
    void sent(std::uint32_t frame, std::size_t bytes, double now, bool final);
    // The viewer acknowledged a frame: the link is measured and the level follows it.
    void acked(std::uint32_t frame, double now);

    const Level& level() const { return kLevels[level_]; }
    int final_jpeg_quality() const;
    // Bytes per second the link has been seen to carry; 0 before the first measure.
    double link_bytes_per_second() const;

private:
    struct InFlight {
        std::uint32_t frame;
        std::size_t bytes;
        double sent_at;
        int level;
        bool final;
    };
    struct Sample {
        double at, bytes_per_second;
    };
    void choose_level(double now);

    double target_fps_;
    int level_ = 0;
    std::deque<InFlight> in_flight_;
    std::deque<Sample> samples_;  // of the last kWindowSeconds
    double last_ack_at_ = -1;
    // A frame of the first level, estimated from the last moving frames' sizes; 0: none yet.
    double first_level_bytes_ = 0;
};

}  // namespace bolyai
