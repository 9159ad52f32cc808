// The topology of docker-compose.yml without Docker: three `bolyai serve` on loopback behind
// nginx (the Debian package) running the repo's deploy/nginx.conf.template, rendered by
// deploy/render-nginx-conf.sh. Viewers are headless clients that reconnect the way the page does.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "bench/server_process.h"
#include "bench/viewer.h"

namespace bolyai {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// nginx in the foreground with a temporary prefix (config, pid, temp files, its log); stopped,
// workers and all, when this goes away.
class Nginx {
public:
    Nginx(int port, const std::vector<int>& upstream_ports) : port_(port) {
        std::string pattern = (fs::temp_directory_path() / "bolyai-nginx-XXXXXX").string();
        prefix_ = mkdtemp(pattern.data());
        // Run as root (CI), nginx's workers are `nobody` and must reach the temp files.
        chmod(prefix_.c_str(), 0755);
        fs::create_directories(prefix_ / "temp");
        std::string command = "bash '" + std::string(BOLYAI_SOURCE_DIR) + "/deploy/render-nginx-conf.sh' 127.0.0.1:" +
                              std::to_string(port);
        for (int upstream : upstream_ports) command += " 127.0.0.1:" + std::to_string(upstream);
        command += " > '" + (prefix_ / "nginx.conf").string() + "'";
        rendered_ = std::system(command.c_str()) == 0;
        if (!rendered_) return;
        pid_ = fork();
        if (pid_ == 0) {
            setpgid(0, 0);                   // its workers with it, for the SIGKILL below
            prctl(PR_SET_PDEATHSIG, SIGTERM);  // and gone if this test process dies
            if (!std::freopen((prefix_ / "nginx.log").c_str(), "w", stderr) || !std::freopen("/dev/null", "w", stdout)) _exit(126);
            std::string prefix = prefix_.string() + "/", config = (prefix_ / "nginx.conf").string();
            execlp("nginx", "nginx", "-p", prefix.c_str(), "-c", config.c_str(), "-e", "stderr", nullptr);
            _exit(127);
        }
        for (int attempt = 0; attempt < 400 && http_get(port_, "/healthz").empty(); ++attempt)
            std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    ~Nginx() {
        if (pid_ > 0) {
            kill(pid_, SIGTERM);
            int status = 0;
            for (int i = 0; i < 100 && waitpid(pid_, &status, WNOHANG) == 0; ++i)
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            kill(-pid_, SIGKILL);
            waitpid(pid_, &status, 0);
        }
        fs::remove_all(prefix_);
    }
    Nginx(const Nginx&) = delete;
    Nginx& operator=(const Nginx&) = delete;

    int port() const { return port_; }
    bool running() const { return rendered_ && pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }
    std::string log() const {
        std::ifstream file(prefix_ / "nginx.log");
        return std::string((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    }

private:
    int port_;
    fs::path prefix_;
    bool rendered_ = false;
    pid_t pid_ = -1;
};

// Three instances named bolyai-a, -b, -c behind nginx, which they trust to name the client.
class Cluster {
public:
    explicit Cluster(int connections_per_address = 64) {
        std::vector<int> ports;
        for (const char* name : {"bolyai-a", "bolyai-b", "bolyai-c"}) {
            int port = free_loopback_port();
            ports.push_back(port);
            servers_[name] = std::make_unique<ServerProcess>(
                BOLYAI_BINARY, port,
                std::vector<std::string>{"--scenes", std::string(BOLYAI_SOURCE_DIR) + "/scenes", "--web",
                                         std::string(BOLYAI_SOURCE_DIR) + "/web", "--instance-id", name,
                                         "--trusted-proxies", "127.0.0.1", "--max-connections-per-address",
                                         std::to_string(connections_per_address),
                                         "--max-width", "64", "--max-height", "48"});
        }
        nginx_ = std::make_unique<Nginx>(free_loopback_port(), ports);
    }
    int port() const { return nginx_->port(); }
    const Nginx& nginx() const { return *nginx_; }
    bool all_running() const {
        if (!nginx_->running()) return false;
        for (const auto& [name, server] : servers_)
            if (!server->alive()) return false;
        return true;
    }
    void stop(const std::string& instance) { servers_.erase(instance); }

private:
    std::map<std::string, std::unique_ptr<ServerProcess>> servers_;
    std::unique_ptr<Nginx> nginx_;  // last: stopped first
};

constexpr int kViewersPerRoom = 2;

// Rooms room-0 .. room-(count-1), each with two viewers through the proxy.
std::map<std::string, std::vector<std::unique_ptr<Viewer>>> fill_rooms(const Cluster& cluster, int count) {
    std::map<std::string, std::vector<std::unique_ptr<Viewer>>> rooms;
    for (int r = 0; r < count; ++r) {
        std::string room = "room-" + std::to_string(r);
        for (int v = 0; v < kViewersPerRoom; ++v) rooms[room].push_back(std::make_unique<Viewer>(cluster.port(), room, 64, 48));
    }
    return rooms;
}

TEST(ScaleOut, ViewersOfARoomMeetOnOneInstanceAndRoomsSpread) {
    Cluster cluster;
    ASSERT_TRUE(cluster.all_running()) << cluster.nginx().log();
    auto rooms = fill_rooms(cluster, 12);
    std::set<std::string> used;
    for (auto& [room, viewers] : rooms) {
        ASSERT_TRUE(viewers[0]->connected()) << room << "\n" << cluster.nginx().log();
        for (auto& viewer : viewers) {
            EXPECT_EQ(viewer->instance(), viewers[0]->instance()) << room;
            EXPECT_TRUE(viewer->frame(5000)) << room << " shows nothing";
        }
        used.insert(viewers[0]->instance());
        // Plain HTTP with the room in the query goes the same way (the page itself, /healthz).
        std::string health = http_get(cluster.port(), "/healthz?room=" + room);
        EXPECT_NE(health.find("X-Bolyai-Instance: " + viewers[0]->instance()), std::string::npos) << health;
    }
    // Twelve rooms on one of three instances by chance: (1/3)^11 for evenly spread hash points.
    EXPECT_GE(used.size(), 2u) << "every room landed on " << *used.begin();
}

TEST(ScaleOut, WhenAnInstanceStopsItsViewersRejoinElsewhereAndOtherRoomsStay) {
    Cluster cluster;
    ASSERT_TRUE(cluster.all_running()) << cluster.nginx().log();
    auto rooms = fill_rooms(cluster, 9);
    for (auto& [room, viewers] : rooms)
        for (auto& viewer : viewers) ASSERT_TRUE(viewer->connected()) << room << "\n" << cluster.nginx().log();
    const std::string stopped = rooms.at("room-0")[0]->instance();
    std::set<std::string> moving, staying;
    std::map<Viewer*, int> viewer_ids;  // of the staying viewers, which must keep their connection
    for (auto& [room, viewers] : rooms) {
        (viewers[0]->instance() == stopped ? moving : staying).insert(room);
        if (viewers[0]->instance() != stopped)
            for (auto& viewer : viewers) viewer_ids[viewer.get()] = viewer->viewer_id();
    }
    ASSERT_FALSE(staying.empty()) << "all nine rooms are on " << stopped;

    cluster.stop(stopped);
    for (const auto& room : moving) {
        for (auto& viewer : rooms.at(room)) {
            for (int i = 0; i < 50 && viewer->connected(); ++i) viewer->frame(200);  // the close arrives via the proxy
            ASSERT_FALSE(viewer->connected()) << room << " still connected to the stopped " << stopped;
            ASSERT_TRUE(viewer->reconnect(std::chrono::seconds(15))) << room << "\n" << cluster.nginx().log();
            EXPECT_NE(viewer->instance(), stopped) << room;
            EXPECT_TRUE(viewer->frame(5000)) << room << " shows nothing after rejoining";
        }
        EXPECT_EQ(rooms.at(room)[0]->instance(), rooms.at(room)[1]->instance()) << room << " split up";
    }
    for (const auto& room : staying)
        for (auto& viewer : rooms.at(room)) {
            viewer->input(json::array({{{"kind", "mouse"}, {"dx", 30}, {"dy", 0}}}));
            std::optional<protocol::FrameHeader> shown;
            for (int i = 0; i < 20 && !(shown && shown->last_input_seq == viewer->seq()); ++i) shown = viewer->frame(1000);
            ASSERT_TRUE(shown) << room << " stopped streaming";
            EXPECT_EQ(shown->last_input_seq, viewer->seq()) << room;
            EXPECT_TRUE(viewer->connected()) << room << " lost its connection";
            EXPECT_EQ(viewer->viewer_id(), viewer_ids.at(viewer.get())) << room << " was reconnected";
        }
}

TEST(ScaleOut, ThroughTheProxyEachClientAddressHasItsOwnLimit) {
    Cluster cluster(1);
    ASSERT_TRUE(cluster.all_running()) << cluster.nginx().log();
    // Every connection reaches the instance from nginx's 127.0.0.1; the limit must count the
    // clients' own addresses, which nginx reports in X-Real-IP.
    WsClient first(cluster.port(), "/ws?room=limits", "", "127.0.0.2");
    WsClient other(cluster.port(), "/ws?room=limits", "", "127.0.0.3");
    EXPECT_TRUE(first.connected()) << first.handshake();
    EXPECT_TRUE(other.connected()) << other.handshake();
    // Claiming another address does not help: nginx replaces the client's own X-Real-IP.
    WsClient second(cluster.port(), "/ws?room=limits", "X-Real-IP: 10.0.0.1\r\n", "127.0.0.2");
    EXPECT_FALSE(second.connected());
    EXPECT_NE(second.handshake().find(" 429 "), std::string::npos) << second.handshake();
}

}  // namespace
}  // namespace bolyai
