// The transcendental functions of shading, for a packet's sixteen lanes at once: log2 and exp2
// written out as short series in loops GCC vectorises. glibc's scalar functions would be called
// once per lane, and its vector powf (libmvec, with -ffast-math) is slower than these
// (docs/decisions/0009-shading-in-vector-loops.md).
#pragma once

#include "util/lanes.h"

namespace bolyai {

// The Phong highlight's falloff about the mirror direction: lobe[k] = max(r_dot_v[k], 0) ^ exponent[k]
// (r_dot_v taken at most 1), within 1e-6.
void highlight_lobes(const float* r_dot_v, const float* exponent, float* lobe);

// The mip level whose texels match a footprint of texels[k] texels of level 0: log2 of it,
// negative (magnified) below one texel; footprints below 1e-8 texels count as 1e-8. Within 1e-6.
void mip_levels(const float* texels, float* level);

}  // namespace bolyai
