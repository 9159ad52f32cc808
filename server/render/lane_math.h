// The transcendental functions of shading, for a packet's sixteen lanes at once. Their own
// translation unit, compiled with -ffast-math: that is what lets GCC call glibc's vector log2f
// (libmvec) on eight or sixteen lanes at a time, where the renderer's own loops would call it
// once per lane. The highlight's power is written out as exp2(n log2 x), in loops that vectorise.
#pragma once

namespace bolyai {

inline constexpr int kMathLanes = 16;

// The Phong highlight's falloff about the mirror direction: lobe[k] = max(r_dot_v[k], 0) ^ exponent[k]
// (r_dot_v taken at most 1), within 1e-6.
void highlight_lobes(const float* r_dot_v, const float* exponent, float* lobe);

// The mip level whose texels match a footprint of texels[k] texels of level 0: log2 of it,
// negative (magnified) below one texel; footprints below 1e-8 texels count as 1e-8.
void mip_levels(const float* texels, float* level);

}  // namespace bolyai
