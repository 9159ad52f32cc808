// Who may open a WebSocket (net/admission.h), without sockets: the Origin rules, addresses, and
// whose word about the client's address counts.
#include <gtest/gtest.h>

#include "net/admission.h"

namespace bolyai {
namespace {

TEST(Admission, OriginsByDefaultAreTheRequestsOwnHostAndLocalhost) {
    const std::vector<std::string> none;
    EXPECT_TRUE(origin_allowed("", "bolyai.example", none));
    EXPECT_TRUE(origin_allowed("https://bolyai.example", "bolyai.example", none));
    EXPECT_TRUE(origin_allowed("http://Bolyai.Example:8080", "bolyai.example:8080", none));
    EXPECT_FALSE(origin_allowed("http://bolyai.example:9999", "bolyai.example:8080", none)) << "another port is another origin";
    EXPECT_TRUE(origin_allowed("http://localhost:5173", "bolyai.example", none));
    EXPECT_TRUE(origin_allowed("http://[::1]:5173", "bolyai.example", none));
    EXPECT_TRUE(origin_allowed("http://127.0.0.1", "bolyai.example", none));
    EXPECT_FALSE(origin_allowed("http://localhost.evil.example", "bolyai.example", none));
    EXPECT_FALSE(origin_allowed("http://127.0.0.1.evil.example:80", "bolyai.example", none));
    EXPECT_FALSE(origin_allowed("null", "bolyai.example", none));
    EXPECT_FALSE(origin_allowed("file://", "bolyai.example", none));
    EXPECT_FALSE(origin_allowed("ftp://bolyai.example", "bolyai.example", none));
    EXPECT_FALSE(origin_allowed("https://bolyai.example/path", "bolyai.example", none));
}

TEST(Admission, AListReplacesTheDefault) {
    const std::vector<std::string> listed = {"https://bolyai.example", "http://lab.example:8080"};
    EXPECT_TRUE(origin_allowed("https://BOLYAI.example", "anything", listed));
    EXPECT_TRUE(origin_allowed("http://lab.example:8080", "anything", listed));
    EXPECT_FALSE(origin_allowed("http://lab.example", "anything", listed));
    EXPECT_FALSE(origin_allowed("http://localhost:5173", "localhost:5173", listed));
    EXPECT_TRUE(origin_allowed("", "anything", listed)) << "no Origin: not a browser";
    EXPECT_TRUE(origin_allowed("https://anywhere.example", "x", {"*"}));
}

TEST(Admission, HostsAreThoseTheServerAnswersTo) {
    const std::vector<std::string> none;
    for (const char* host : {"localhost", "localhost:8080", "LOCALHOST.", "app.localhost:5173", "127.0.0.1:8080", "10.0.0.7",
                             "[::1]:8080", "[2001:db8::1]", "", "bolyai-box:8080", "Bolyai-Box"})
        EXPECT_TRUE(host_allowed(host, none, "bolyai-box")) << host;
    for (const char* host : {"evil.example", "evil.example:8080", "localhost.evil.example", "127.0.0.1.evil.example",
                             "bolyai-box.evil.example", "[::1].evil"})
        EXPECT_FALSE(host_allowed(host, none, "bolyai-box")) << host;
    const std::vector<std::string> listed = {"bolyai.example", ".lab.example"};
    EXPECT_TRUE(host_allowed("Bolyai.Example:443", listed, ""));
    EXPECT_TRUE(host_allowed("lab.example", listed, ""));
    EXPECT_TRUE(host_allowed("a.b.lab.example", listed, ""));
    EXPECT_FALSE(host_allowed("xlab.example", listed, ""));
    EXPECT_FALSE(host_allowed("bolyai.example.evil", listed, ""));
    EXPECT_TRUE(host_allowed("anything.example", {"*"}, ""));
}

TEST(Admission, AddressesInCanonicalText) {
    EXPECT_EQ(address_text(std::string("\x7f\x00\x00\x01", 4)), "127.0.0.1");
    EXPECT_EQ(address_text(std::string("\0\0\0\0\0\0\0\0\0\0\xff\xff\x0a\x00\x00\x07", 16)), "10.0.0.7") << "IPv4-mapped";
    EXPECT_EQ(address_text(std::string(15, '\0') + "\x01"), "::1");
    EXPECT_EQ(address_text("abc"), "");
    EXPECT_EQ(canonical_address(" 10.0.0.1 "), "10.0.0.1");
    EXPECT_EQ(canonical_address("0:0:0:0:0:0:0:1"), "::1");
    EXPECT_EQ(canonical_address("::ffff:192.168.1.2"), "192.168.1.2");
    EXPECT_EQ(canonical_address("10.0.0.1; drop"), "");
    EXPECT_EQ(canonical_address("unknown"), "");
}

TEST(Admission, OnlyATrustedProxyNamesTheClient) {
    const std::vector<std::string> proxy = {"10.1.0.2"};
    EXPECT_EQ(client_address("203.0.113.5", "10.9.9.9", "10.8.8.8", proxy), "203.0.113.5") << "not the proxy";
    EXPECT_EQ(client_address("203.0.113.5", "10.9.9.9", "", {}), "203.0.113.5") << "no proxy trusted";
    EXPECT_EQ(client_address("10.1.0.2", "198.51.100.7", "1.1.1.1, 198.51.100.8", proxy), "198.51.100.7") << "X-Real-IP first";
    EXPECT_EQ(client_address("10.1.0.2", "", "1.1.1.1, 198.51.100.8", proxy), "198.51.100.8") << "the entry the proxy added";
    EXPECT_EQ(client_address("10.1.0.2", "garbage", "", proxy), "10.1.0.2") << "a report that is no address counts as the proxy";
}

TEST(Admission, CountsConnectionsPerAddress) {
    AddressCounts counts;
    counts.add("10.0.0.1");
    counts.add("10.0.0.1");
    counts.add("10.0.0.2");
    EXPECT_EQ(counts.count("10.0.0.1"), 2);
    counts.remove("10.0.0.1");
    counts.remove("10.0.0.1");
    counts.remove("10.0.0.1");  // more closes than opens never go below nothing
    EXPECT_EQ(counts.count("10.0.0.1"), 0);
    EXPECT_EQ(counts.count("10.0.0.2"), 1);
    EXPECT_EQ(counts.count("10.0.0.3"), 0);
}

}  // namespace
}  // namespace bolyai
