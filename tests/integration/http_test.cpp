// Plain HTTP against a real `bolyai serve`, over raw sockets where no ordinary client would do
// what the test does: pipelined floods, HTTP/1.0, HEAD, malformed requests, foreign Host headers.
#include <gtest/gtest.h>

#include <memory>
#include <thread>

#include "bench/http_client.h"
#include "support/raw_connection.h"
#include "support/scripted_viewer.h"
#include "support/test_server.h"

namespace bolyai::testing {
namespace {

std::string get(const std::string& path, const std::string& host = "127.0.0.1") {
    return "GET " + path + " HTTP/1.1\r\nHost: " + host + "\r\n\r\n";
}

TEST(Http, PipelinedRequestsOnASocketNeverReadDoNotGrowMemory) {
    TestServer server;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    long before = server.resident_kib();
    {
        RawConnection flood(server.port(), {.receive_buffer = 4096});
        std::string requests;
        for (int i = 0; i < 2000; ++i) requests += get("/assets/app.js");  // 2000 answers of 64 KiB
        flood.send(requests);
        std::this_thread::sleep_for(std::chrono::milliseconds(1500));
        long during = server.resident_kib();
        EXPECT_LT(during - before, 16 * 1024) << "server memory grew from " << before << " to " << during << " KiB";
    }
    EXPECT_NE(http_get(server.port(), "/").find("200 OK"), std::string::npos);
}

TEST(Http, ThePerAddressLimitCountsPlainHttpConnections) {
    TestServer server({"--max-connections-per-address", "2"});
    WsClient first(server.port()), second(server.port());
    ASSERT_TRUE(first.connected() && second.connected());
    HttpAnswer refused = raw_request(server.port(), get("/"));
    EXPECT_EQ(refused.status(), "429") << refused.head;
    EXPECT_TRUE(refused.has_header("X-Bolyai-Instance: ")) << refused.head;
    // Idle keep-alive connections give way to new ones of their address.
    WsClient other_address(server.port(), "/ws", "", "127.0.0.2");
    std::vector<std::unique_ptr<RawConnection>> idle;
    for (int i = 0; i < 3; ++i) {
        idle.push_back(std::make_unique<RawConnection>(server.port(), RawOptions{.source = "127.0.0.3"}));
        idle.back()->send(get("/"));
        EXPECT_NE(idle.back()->receive_until("</title>").find("200 OK"), std::string::npos) << "connection " << i;
    }
}

TEST(Http, OnlyHostsTheServerAnswersToAreServed) {
    TestServer server;
    std::string port = std::to_string(server.port());
    for (const std::string& host : {"127.0.0.1:" + port, "localhost:" + port, "[::1]:" + port, std::string("localhost"),
                                    "app.localhost:" + port, "10.1.2.3:" + port})
        EXPECT_EQ(raw_request(server.port(), get("/", host)).status(), "200") << host;
    // A page of evil.example whose name was made to resolve to 127.0.0.1 (DNS rebinding) is its own
    // origin, and used to be let in.
    HttpAnswer page = raw_request(server.port(), get("/", "evil.example:" + port));
    EXPECT_EQ(page.status(), "403") << page.head;
    EXPECT_NE(page.body.find("--allowed-hosts"), std::string::npos) << page.body;
    EXPECT_EQ(upgrade_status(server.port(), "Host: evil.example:" + port + "\r\nOrigin: http://evil.example:" + port + "\r\n"),
              "403");
    EXPECT_EQ(raw_request(server.port(), get("/healthz", "evil.example")).status(), "403");

    TestServer listed({"--allowed-hosts", "bolyai.example,.lab.example"});
    std::string listed_port = std::to_string(listed.port());
    EXPECT_EQ(raw_request(listed.port(), get("/", "bolyai.example")).status(), "200");
    EXPECT_EQ(raw_request(listed.port(), get("/", "BOLYAI.example:" + listed_port)).status(), "200");
    EXPECT_EQ(raw_request(listed.port(), get("/", "a.lab.example")).status(), "200");
    EXPECT_EQ(raw_request(listed.port(), get("/", "lab.example")).status(), "200");
    EXPECT_EQ(raw_request(listed.port(), get("/", "bolyai.example.evil")).status(), "403");
    EXPECT_EQ(raw_request(listed.port(), get("/", "localhost")).status(), "200") << "localhost stays allowed";
    EXPECT_EQ(upgrade_status(listed.port(), "Host: bolyai.example\r\nOrigin: https://bolyai.example\r\n"), "101");

    setenv("BOLYAI_ALLOWED_HOSTS", "env.example", 1);
    TestServer by_env;
    unsetenv("BOLYAI_ALLOWED_HOSTS");
    EXPECT_EQ(raw_request(by_env.port(), get("/", "env.example")).status(), "200");
}

TEST(Http, HeadAnswersWithTheHeadersAlone) {
    TestServer server;
    HttpAnswer index = raw_request(server.port(), "HEAD / HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(index.status(), "200") << index.head;
    EXPECT_TRUE(index.has_header("Content-Length: 48")) << index.head;  // of the test client's index.html
    EXPECT_TRUE(index.has_header("text/html")) << index.head;
    EXPECT_EQ(index.body, "");
    HttpAnswer missing = raw_request(server.port(), "HEAD /nothing.html HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(missing.status(), "404") << missing.head;
    EXPECT_EQ(missing.body, "");
    HttpAnswer health = raw_request(server.port(), "HEAD /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(health.status(), "200") << health.head;
    EXPECT_EQ(health.body, "");
}

TEST(Http, OneZeroRequestsAreServedAndTheConnectionClosed) {
    TestServer server;
    RawConnection connection(server.port());
    connection.send("GET / HTTP/1.0\r\n\r\n");  // no Host: HTTP/1.0 has none
    std::string response = connection.receive_all(1500);
    HttpAnswer answer = split_http_answer(response);
    EXPECT_EQ(answer.status(), "200") << answer.head;
    EXPECT_NE(answer.body.find("Bolyai test client"), std::string::npos);
    EXPECT_TRUE(connection.closed_by_peer(2000)) << "an HTTP/1.0 answer ends with the connection";
    EXPECT_EQ(upgrade_status(server.port(), "", "/ws"), "101");
    HttpAnswer upgrade = raw_request(server.port(),
                                     "GET /ws HTTP/1.0\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                                     "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n");
    EXPECT_EQ(upgrade.status(), "400") << "WebSockets need HTTP/1.1: " << upgrade.head;
}

TEST(Http, MalformedRequestsAreAnsweredByTheInstance) {
    TestServer server({"--instance-id", "refusing-instance"});
    const std::pair<std::string, std::string> cases[] = {
        {"GET / HTTP/1.1\r\n\r\n", "400"},                                            // no Host
        {"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: " + std::string(8000, 'a'), "431"},  // headers without end
        {"GET / HTTP/2.7\r\nHost: 127.0.0.1\r\n\r\n", "505"},
    };
    for (const auto& [request, status] : cases) {
        HttpAnswer answer = raw_request(server.port(), request);
        EXPECT_EQ(answer.status(), status) << answer.head;
        EXPECT_TRUE(answer.has_header("X-Bolyai-Instance: refusing-instance")) << answer.head;
    }
    EXPECT_TRUE(server.alive());
}

}  // namespace
}  // namespace bolyai::testing
