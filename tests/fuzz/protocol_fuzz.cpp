// Client message parsing and frame header decoding on arbitrary bytes: every message is a typed
// value or a ParseError naming what was wrong; a decoded header encodes back to the same bytes.
#include <cstdint>
#include <cstring>
#include <string_view>

#include "fuzz_files.h"
#include "net/protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace bolyai::protocol;
    std::string_view bytes = bolyai::fuzz::as_text(data, size);
    auto parsed = parse_client_message(bytes);
    if (auto* error = std::get_if<ParseError>(&parsed); error && (error->code.empty() || error->message.empty()))
        __builtin_trap();
    auto header = decode_frame_header(bytes);
    if (header) {
        auto encoded = encode_frame_header(header.value());
        if (std::memcmp(encoded.data(), bytes.data(), kFrameHeaderSize) != 0) __builtin_trap();
    }
    return 0;
}
