// The transcendental functions of shading, for a packet's sixteen lanes at once. Their own
// translation unit, compiled with -ffast-math: that is what lets GCC call glibc's vector powf and
// log2f (libmvec) on eight or sixteen lanes at a time, where the renderer's own loops would call
// them once per lane.
#pragma once

namespace bolyai {

inline constexpr int kMathLanes = 16;

// The Phong highlight's falloff about the mirror direction: lobe[k] = max(r_dot_v[k], 0) ^ exponent[k].
void highlight_lobes(const float* r_dot_v, const float* exponent, float* lobe);

// The mip level whose texels match a footprint of texels[k] texels of level 0: log2 of it,
// negative (magnified) below one texel; footprints below 1e-8 texels count as 1e-8.
void mip_levels(const float* texels, float* level);

}  // namespace bolyai
