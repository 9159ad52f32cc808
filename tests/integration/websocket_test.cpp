// The WebSocket layer's rules (RFC 6455) against a real `bolyai serve`, with frames no browser
// would send, and a shutdown that does not wait on clients ignoring it.
#include <gtest/gtest.h>

#include "support/scripted_viewer.h"
#include "support/test_server.h"

namespace bolyai::testing {
namespace {

TEST(WebSocket, UnmaskedClientFramesAreAProtocolError) {
    TestServer server;
    WsClient client(server.port());
    ASSERT_TRUE(client.connected());
    client.send_frame(1, R"({"type": "hello", "protocol": 1})", /*masked=*/false);
    auto closed = client.receive_kind(8, 3000);
    ASSERT_TRUE(closed) << "no close frame";
    EXPECT_EQ(closed->close_code(), 1002);
}

TEST(WebSocket, InvalidCloseCodesAreAnsweredWithAProtocolError) {
    TestServer server;
    for (int code : {999, 1004, 1005, 1006, 1015, 2000, 2999, 5000}) {
        WsClient client(server.port());
        ASSERT_TRUE(client.connected());
        client.send_close(code);
        auto closed = client.receive_kind(8, 3000);
        ASSERT_TRUE(closed) << code;
        EXPECT_EQ(closed->close_code(), 1002) << "close code " << code;
    }
    WsClient one_byte(server.port());
    one_byte.send_frame(8, "x");  // a close payload of one byte has no code and is malformed
    auto closed = one_byte.receive_kind(8, 3000);
    ASSERT_TRUE(closed);
    EXPECT_EQ(closed->close_code(), 1002);
    WsClient polite(server.port());
    polite.send_close(1000, "bye");
    auto echoed = polite.receive_kind(8, 3000);
    ASSERT_TRUE(echoed);
    EXPECT_EQ(echoed->close_code(), 1000) << "a valid close is echoed";
}

TEST(WebSocket, ShutdownDoesNotWaitForClientsThatIgnoreTheClose) {
    TestServer server;
    WsClient deaf(server.port());
    greet(deaf, "deaf");
    ASSERT_TRUE(next_frame(deaf));
    // The client never reads again, so never answers the server's close.
    double seconds = server.stop(8);
    EXPECT_GE(seconds, 0) << "still running 8 s after SIGTERM";
    EXPECT_LT(seconds, 4) << "took " << seconds << " s to stop";
}

}  // namespace
}  // namespace bolyai::testing
