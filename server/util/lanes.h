// The width of every packet: sixteen lanes, one ray or shading point each, as Embree's 16-wide
// queries (RTCRay16) take them; the renderer's packets are square blocks of pixels, one ray a
// lane. Every structure-of-arrays loop runs over these lanes, so that it compiles to a few
// vector instructions.
#pragma once

#include <cstdint>

namespace bolyai {

inline constexpr int kLanes = 16;
inline constexpr int kPacketSide = 4;  // pixels along each side of a packet
static_assert(kPacketSide * kPacketSide == kLanes);

// A set of a packet's lanes, lane k as bit k.
using LaneMask = std::uint32_t;
static_assert(kLanes <= 32, "a lane mask holds a bit for each lane");

inline constexpr LaneMask kAllLanes = LaneMask((std::uint64_t(1) << kLanes) - 1);

}  // namespace bolyai
