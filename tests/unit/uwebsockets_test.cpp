// The pinned uWebSockets build links and serves: an HTTP request over loopback gets its answer.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include <App.h>

#include "bench/http_client.h"

namespace {

using bolyai::http_get;

TEST(UWebSockets, ServesHttpOnLoopback) {
    std::atomic<int> port{0};
    us_listen_socket_t* listener = nullptr;
    uWS::Loop* loop = nullptr;
    std::thread server([&] {
        loop = uWS::Loop::get();
        uWS::App()
            .get("/hello", [](auto* response, auto*) { response->end("hello from uWebSockets"); })
            .listen("127.0.0.1", 0, [&](us_listen_socket_t* socket) {
                listener = socket;
                port = socket ? us_socket_local_port(0, reinterpret_cast<us_socket_t*>(socket)) : -1;
            })
            .run();
    });
    while (port == 0) std::this_thread::yield();
    ASSERT_GT(port.load(), 0);
    std::string response = http_get(port, "/hello");
    EXPECT_NE(response.find("200 OK"), std::string::npos) << response;
    EXPECT_NE(response.find("hello from uWebSockets"), std::string::npos) << response;
    loop->defer([&] { us_listen_socket_close(0, listener); });
    server.join();
}

}  // namespace
