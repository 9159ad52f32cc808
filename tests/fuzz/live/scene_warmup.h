// Loads every scene of the server's catalog once, through a viewer of its own that selects each
// in turn in a room of its own: the server keeps loaded scenes, so memory measured after this is
// its working set, not its scene cache filling.
#pragma once

#include <string>
#include <vector>

#include "well_behaved_viewer.h"

namespace bolyai::live {

class SceneWarmup {
public:
    SceneWarmup(int port, const std::string& source, std::vector<std::string> catalog)
        : viewer_(port, ViewerSpec{source, "warm-up", 64, 48, 5, ""}), catalog_(std::move(catalog)) {}

    // Selects the next scene once the room shows the last one; true when all have been shown.
    bool step(Clock::time_point now) {
        viewer_.step(now);
        if (viewer_.room_messages() == 0) return false;  // not in the room yet
        while (next_ < catalog_.size() && viewer_.scene() == catalog_[next_]) {
            ++next_;
            asked_ = false;
        }
        if (next_ == catalog_.size()) return true;
        if (!asked_) {
            viewer_.select_scene(catalog_[next_]);
            asked_ = true;
            asked_at_ = now;
        }
        return false;
    }
    WellBehavedViewer& viewer() { return viewer_; }
    // The scene being loaded, and since when.
    const std::string& loading() const { return catalog_.at(next_); }
    double loading_seconds(Clock::time_point now) const { return std::chrono::duration<double>(now - asked_at_).count(); }
    std::size_t loaded() const { return next_; }

private:
    WellBehavedViewer viewer_;
    std::vector<std::string> catalog_;
    std::size_t next_ = 0;
    bool asked_ = false;
    Clock::time_point asked_at_ = Clock::now();  // of the first select, or of joining
};

}  // namespace bolyai::live
