// The C++ side of the wire protocol against the shared vectors in protocol/vectors/.
#include <gtest/gtest.h>

#include <fstream>

#include "net/protocol.h"

namespace bolyai::protocol {
namespace {

const std::filesystem::path kVectors = std::filesystem::path(BOLYAI_SOURCE_DIR) / "protocol/vectors";

nlohmann::json read_vectors(const char* name) {
    std::ifstream file(kVectors / name);
    EXPECT_TRUE(file) << name;
    return nlohmann::json::parse(file);
}

std::vector<std::uint8_t> from_hex(const std::string& hex) {
    std::vector<std::uint8_t> bytes;
    for (std::size_t i = 0; i + 1 < hex.size(); i += 2) bytes.push_back(std::uint8_t(std::stoi(hex.substr(i, 2), nullptr, 16)));
    return bytes;
}

TEST(Protocol, ValidClientMessagesParse) {
    auto vectors = read_vectors("client_messages.json");
    ASSERT_GT(vectors["valid"].size(), 10u);
    for (const auto& v : vectors["valid"]) {
        auto parsed = parse_client_message(v["message"].dump());
        EXPECT_TRUE(std::holds_alternative<ClientMessage>(parsed))
            << v["name"] << ": " << (std::holds_alternative<ParseError>(parsed) ? std::get<ParseError>(parsed).message : "");
    }
}

TEST(Protocol, InvalidClientMessagesAreRejectedWithTheirCode) {
    auto vectors = read_vectors("client_messages.json");
    ASSERT_GT(vectors["invalid"].size(), 10u);
    for (const auto& v : vectors["invalid"]) {
        auto parsed = parse_client_message(v["text"].get<std::string>());
        ASSERT_TRUE(std::holds_alternative<ParseError>(parsed)) << v["name"];
        const auto& error = std::get<ParseError>(parsed);
        EXPECT_EQ(error.code, v["error"].get<std::string>()) << v["name"] << ": " << error.message;
        EXPECT_FALSE(error.message.empty());
    }
}

TEST(Protocol, ParsedFieldsCarryTheValues) {
    auto parsed = parse_client_message(R"({"type": "input", "seq": 7, "events": [{"kind": "mouse", "dx": 12.5, "dy": -3}, {"kind": "key", "key": "d", "down": true}]})");
    ASSERT_TRUE(std::holds_alternative<ClientMessage>(parsed));
    const auto& input = std::get<Input>(std::get<ClientMessage>(parsed));
    EXPECT_EQ(input.seq, 7u);
    ASSERT_EQ(input.events.size(), 2u);
    EXPECT_DOUBLE_EQ(input.events[0].dx, 12.5);
    EXPECT_EQ(input.events[1].key, 'd');
    EXPECT_TRUE(input.events[1].down);
    EXPECT_EQ(std::get<ParseError>(parse_client_message(std::string(kMaxMessageBytes + 1, ' '))).code, "too_large");
}

TEST(Protocol, FrameHeadersMatchTheVectorBytes) {
    auto vectors = read_vectors("frame_headers.json");
    ASSERT_EQ(vectors["size"].get<std::size_t>(), kFrameHeaderSize);
    for (const auto& v : vectors["valid"]) {
        const auto& f = v["fields"];
        FrameHeader header;
        header.flags = f["flags"];
        header.frame_id = f["frame_id"];
        header.last_input_seq = f["last_input_seq"];
        header.width = f["width"];
        header.height = f["height"];
        header.render_us = f["render_us"];
        header.encode_us = f["encode_us"];
        header.samples = f["samples"];
        auto bytes = encode_frame_header(header);
        EXPECT_EQ(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), from_hex(v["hex"])) << v["name"];
        auto decoded = decode_frame_header(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
        ASSERT_TRUE(decoded) << v["name"];
        EXPECT_EQ(decoded->frame_id, header.frame_id);
        EXPECT_EQ(decoded->samples, header.samples);
    }
    for (const auto& v : vectors["invalid"]) {
        auto bytes = from_hex(v["hex"]);
        auto decoded = decode_frame_header(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
        ASSERT_FALSE(decoded) << v["name"];
        EXPECT_EQ(decoded.error(), v["reason"].get<std::string>());
    }
}

TEST(Protocol, NamesCannotBePaths) {
    EXPECT_TRUE(is_valid_name("1-3d-portal"));
    EXPECT_FALSE(is_valid_name("../etc"));
    EXPECT_FALSE(is_valid_name("a/b"));
    EXPECT_FALSE(is_valid_name(""));
    EXPECT_FALSE(is_valid_name(std::string(65, 'a')));
}

}  // namespace
}  // namespace bolyai::protocol
