// What the benchmarks measure a frame against: a bare Embree loop tracing the renderer's rays,
// and the clocks both are timed by.
#pragma once

#include <chrono>
#include <time.h>
#include <utility>

#include "render/camera.h"
#include "space/world.h"

namespace bolyai {

// Wall time, and the process's CPU time across all threads: on a shared machine the second
// shows the work done whatever else the cores were busy with.
struct Timing {
    double wall_ms, cpu_ms;
};

inline double process_cpu_ms() {
    timespec now;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
    return double(now.tv_sec) * 1e3 + double(now.tv_nsec) * 1e-6;
}

// What work returned, and how long it took.
template <class Result>
struct Timed {
    Result result;
    Timing timing;
};

template <class Work>
auto timed_result(Work&& work) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = process_cpu_ms();
    auto result = work();
    const Timing timing{std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count(),
                        process_cpu_ms() - cpu_start};
    return Timed<decltype(result)>{std::move(result), timing};
}

template <class Work>
Timing timed(Work&& work) {
    return timed_result([&] {
               work();
               return 0;
           })
        .timing;
}

// The bare loop: the same primary rays (4x4 packets, coherent) and one shadow ray per light per
// hit (16 at a time), no shading, no textures, nothing written. What rendering costs at the least.
void trace_bare_rays(const World& world, const Camera& camera, int width, int height);

}  // namespace bolyai
