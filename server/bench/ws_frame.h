// A WebSocket frame as a client sends it (RFC 6455, section 5.2): the first byte, the length in
// 7, 16 or 64 bits, and the payload masked. Written once for bench/ws_client.h and the live
// fuzzer's connections (tests/fuzz/live), which break its rules on purpose.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace bolyai {

// first_byte: FIN, RSV and opcode as they go on the wire. mask: four bytes, or nullptr for an
// unmasked frame, which a client must not send.
inline std::string encode_ws_frame(std::uint8_t first_byte, std::string_view payload, const std::uint8_t* mask) {
    std::string frame;
    frame += char(first_byte);
    const char mask_bit = mask ? char(0x80) : 0;
    if (payload.size() < 126) {
        frame += char(mask_bit | char(payload.size()));
    } else if (payload.size() < 65536) {
        frame += char(mask_bit | 126);
        frame += char(payload.size() >> 8);
        frame += char(payload.size() & 0xff);
    } else {
        frame += char(mask_bit | 127);
        for (int i = 7; i >= 0; --i) frame += char((std::uint64_t(payload.size()) >> (8 * i)) & 0xff);
    }
    if (!mask) return frame.append(payload);
    frame.append(reinterpret_cast<const char*>(mask), 4);
    const std::size_t start = frame.size();
    frame.append(payload);
    for (std::size_t i = 0; i < payload.size(); ++i) frame[start + i] = char(frame[start + i] ^ mask[i % 4]);
    return frame;
}

}  // namespace bolyai
