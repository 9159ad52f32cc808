// Whose frame is rendered next: the viewer that has had the least render time, so that every
// viewer waiting gets an equal share of it whatever its size (start-time fair queueing). A small
// view is then rendered between any two large ones rather than after all of them, and a viewer
// that was idle starts level with the others: it does not bank the time it did not use.
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace bolyai {

template <typename Job>
class FairQueue {
public:
    void push(int viewer, Job job) {
        double start = std::max(now_, finish_[viewer]);
        waiting_.push_back({start, next_order_++, viewer, std::move(job)});
    }
    bool empty() const { return waiting_.empty(); }

    // The job that started least far ahead (in arrival order among equals), and its viewer.
    std::pair<int, Job> pop() {
        auto first = std::min_element(waiting_.begin(), waiting_.end(), [](const Waiting& a, const Waiting& b) {
            return std::make_pair(a.start, a.order) < std::make_pair(b.start, b.order);
        });
        now_ = first->start;
        started_[first->viewer] = first->start;
        std::pair<int, Job> next{first->viewer, std::move(first->job)};
        waiting_.erase(first);
        return next;
    }

    // What the viewer's job popped last cost, once it is done.
    void charge(int viewer, double seconds) {
        auto started = started_.find(viewer);
        if (started != started_.end()) finish_[viewer] = started->second + seconds;
    }

    // A viewer gone: its waiting jobs and its account.
    void forget(int viewer) {
        std::erase_if(waiting_, [&](const Waiting& w) { return w.viewer == viewer; });
        finish_.erase(viewer);
        started_.erase(viewer);
    }

private:
    struct Waiting {
        double start;  // render time the others had had when this job joined
        std::uint64_t order;
        int viewer;
        Job job;
    };
    std::vector<Waiting> waiting_;  // a few per viewer at most: a scan is cheaper than a heap
    std::map<int, double> finish_, started_;
    double now_ = 0;  // the start of the job rendered last
    std::uint64_t next_order_ = 0;
};

}  // namespace bolyai
