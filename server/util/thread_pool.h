// A persistent pool of worker threads for data-parallel loops: frames reuse the same threads
// instead of paying thread start-up per frame.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace bolyai {

class ThreadPool {
public:
    // threads == 0: one per hardware thread.
    explicit ThreadPool(unsigned threads = 0);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    unsigned size() const { return unsigned(workers_.size()) + 1; }
    // Calls body(index, thread) for every index in [0, count), spread over the pool and the
    // calling thread (thread numbers 0 .. size()-1); returns when all are done.
    void parallel_for(std::size_t count, const std::function<void(std::size_t, unsigned)>& body);

    static ThreadPool& shared();

private:
    void work(unsigned thread);
    void run_items(unsigned thread);

    std::vector<std::thread> workers_;
    std::mutex submit_;  // one loop at a time; concurrent callers queue
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    const std::function<void(std::size_t, unsigned)>* body_ = nullptr;
    std::size_t count_ = 0;
    std::atomic<std::size_t> next_{0};
    unsigned busy_ = 0;
    std::uint64_t generation_ = 0;
    bool stopping_ = false;
};

}  // namespace bolyai
