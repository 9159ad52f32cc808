// The pinned uWebSockets build links and serves: an HTTP request over loopback gets its answer.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include <App.h>

namespace {

std::string http_get(int port, const std::string& path) {
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(std::uint16_t(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
        close(fd);
        return "connect failed";
    }
    std::string request = "GET " + path + " HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n";
    (void)!write(fd, request.data(), request.size());
    std::string response;
    char buffer[4096];
    for (ssize_t n; (n = read(fd, buffer, sizeof buffer)) > 0;) response.append(buffer, std::size_t(n));
    close(fd);
    return response;
}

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
