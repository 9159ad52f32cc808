// The Phong highlight's falloff about the mirror direction, (R.V)^n, for a packet's sixteen lanes.
#pragma once

namespace bolyai {

inline constexpr int kHighlightLanes = 16;

// lobe[k] = max(r_dot_v[k], 0) ^ exponent[k]. Its own translation unit, compiled with
// -ffast-math: that is what lets GCC call glibc's vector powf (libmvec) on eight or sixteen lanes
// at once, where the renderer's own loops would call powf once per lane.
void highlight_lobes(const float* r_dot_v, const float* exponent, float* lobe);

}  // namespace bolyai
