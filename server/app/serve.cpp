// The composition root of `bolyai serve`: the scene catalog, the rooms, plain HTTP and the
// WebSocket endpoint on one uWebSockets app, one timer that ticks them, and the shutdown.
#include "app/serve.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdio>

#include <App.h>

#include "net/admission.h"
#include "net/http_service.h"
#include "net/room_registry.h"
#include "net/stream_server.h"
#include "stream/scene_catalog.h"

namespace bolyai {
namespace {

std::atomic<bool> g_stop_requested{false};

void request_stop(int) { g_stop_requested = true; }

// On SIGINT or SIGTERM viewers are sent close 1001 and given this long to answer; whatever is
// still open then is closed (a container's stop timeout is 10 s).
constexpr double kShutdownGraceSeconds = 1;

class Server {
public:
    Server(const ServerConfig& config, SceneCatalog catalog, std::shared_ptr<const LoadedScene> default_scene)
        : config_(config),
          catalog_(std::move(catalog)),
          files_(config.web),
          rooms_(catalog_, config.default_scene, std::move(default_scene), {config.max_rooms, config.max_viewers_per_room}),
          http_({instance_id_of(config), config.allowed_hosts, config.trusted_proxies, config.max_connections_per_address},
                files_, counts_, [this] { return stream_.health(); }),
          stream_(config, catalog_, rooms_, http_, counts_) {}

    int run() {
        uWS::App app;
        app_ = &app;
        http_.attach(app);
        stream_.attach(app);
        app.listen(config_.host, config_.port, [&](us_listen_socket_t* socket) { listen_socket_ = socket; });
        if (!listen_socket_) {
            std::fprintf(stderr, "cannot listen on %s:%d (in use, or not allowed)\n", config_.host.c_str(), config_.port);
            return 1;
        }
        std::printf("Bolyai (instance %s) is serving %s on http://%s:%d/\n", instance_id_of(config_).c_str(),
                    config_.web.c_str(), config_.host.c_str(), config_.port);
        std::fflush(stdout);
        start_timer();
        app.run();
        return 0;
    }

private:
    void start_timer() {
        timer_ = us_create_timer(reinterpret_cast<us_loop_t*>(uWS::Loop::get()), 0, sizeof(Server*));
        *static_cast<Server**>(us_timer_ext(timer_)) = this;
        int interval = tick_interval_ms(config_);
        us_timer_set(timer_, [](us_timer_t* timer) { (*static_cast<Server**>(us_timer_ext(timer)))->tick(); }, interval, interval);
    }

    void tick() {
        if (g_stop_requested && !stopping_) begin_stop();
        if (!stopping_) return stream_.tick();
        if (std::chrono::steady_clock::now() < close_at_) return;
        app_->close();  // every connection still open, answered or not
        us_timer_close(timer_);
    }

    void begin_stop() {
        stopping_ = true;
        us_listen_socket_close(0, listen_socket_);
        http_.close_all();
        bool viewers = stream_.health()["viewers"].get<int>() > 0;
        stream_.close_all();
        auto grace = std::chrono::duration<double>(viewers ? kShutdownGraceSeconds : 0);
        close_at_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(grace);
    }

    const ServerConfig config_;
    SceneCatalog catalog_;
    StaticFiles files_;
    AddressCounts counts_;
    RoomRegistry rooms_;
    HttpService http_;
    StreamServer stream_;  // last: stopped first, before what its frames reach
    uWS::App* app_ = nullptr;
    us_listen_socket_t* listen_socket_ = nullptr;
    us_timer_t* timer_ = nullptr;
    bool stopping_ = false;
    std::chrono::steady_clock::time_point close_at_;
};

}  // namespace

int run_server(const ServerConfig& config) {
    auto catalog = SceneCatalog::scan(config.scenes);
    if (!catalog) return failure(catalog.error(), 1);
    if (!catalog->find(config.default_scene)) {
        std::fprintf(stderr, "default scene '%s' is not in %s\n", config.default_scene.c_str(), config.scenes.c_str());
        return 1;
    }
    if (!std::filesystem::is_regular_file(config.web / "index.html"))
        std::fprintf(stderr, "warning: %s has no index.html (build the client: make web)\n", config.web.c_str());
    auto default_scene = catalog->load(config.default_scene);
    if (!default_scene) {
        std::fprintf(stderr, "default scene '%s': %s\n", config.default_scene.c_str(), default_scene.error().c_str());
        return 1;
    }
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
    std::signal(SIGPIPE, SIG_IGN);
    Server server(config, std::move(catalog.value()), default_scene.value());
    return server.run();
}

namespace {

CLI::Validator instance_id_check() {
    return CLI::Validator(
        [](std::string& id) -> std::string {
            bool ok = !id.empty() && id.size() <= 64 && std::all_of(id.begin(), id.end(), [](unsigned char c) {
                return std::isalnum(c) || c == '.' || c == '_' || c == '-' || c == ':';
            });
            return ok ? "" : "expected 1-64 characters of A-Z a-z 0-9 . _ - :, got '" + id + "'";
        },
        "ID");
}

CLI::Validator address_check() {
    return CLI::Validator(
        [](std::string& address) -> std::string {
            return canonical_address(address).empty() ? "expected an IPv4 or IPv6 address, got '" + address + "'" : "";
        },
        "ADDRESS");
}

void add_stream_options(CLI::App* cmd, ServerConfig& config) {
    cmd->add_option("--max-width", config.max_width, "Largest stream width")->check(CLI::Range(16, 8192))->capture_default_str();
    cmd->add_option("--max-height", config.max_height, "Largest stream height")->check(CLI::Range(16, 8192))->capture_default_str();
    cmd->add_option("--jpeg-quality", config.frames.jpeg_quality, "1..100")->check(CLI::Range(1, 100))->capture_default_str();
    cmd->add_option("--tick", config.tick_hz, "Simulation ticks per second")->check(CLI::Range(10, 1000))->capture_default_str();
    cmd->add_option("--final-jpeg-quality", config.frames.final_jpeg_quality,
                    "1..100, for a still view's last refinement (sent with full-resolution chroma)")
        ->check(CLI::Range(1, 100))
        ->capture_default_str();
    cmd->add_option("--refine-samples", config.frames.refine_samples, "Samples per pixel a still view is refined to")
        ->check(CLI::Range(1, 1024))
        ->capture_default_str();
    cmd->add_option("--max-viewers-per-room", config.max_viewers_per_room)->check(CLI::Range(1, 1000))->capture_default_str();
    cmd->add_option("--max-rooms", config.max_rooms)->check(CLI::Range(1, 10000))->capture_default_str();
    cmd->add_option("--max-viewers", config.max_viewers)->check(CLI::Range(1, 100000))->capture_default_str();
}

void add_network_options(CLI::App* cmd, ServerConfig& config) {
    cmd->add_option("--max-connections-per-address", config.max_connections_per_address,
                    "Open connections (HTTP and WebSocket) one client address may hold")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    cmd->add_option("--instance-id", config.instance_id, "Name in welcome and X-Bolyai-Instance (default: hostname:port)")
        ->check(instance_id_check());
    cmd->add_option("--allowed-hosts", config.allowed_hosts,
                    "Host names (comma-separated; .example.org for it and its subdomains, or *) this server answers "
                    "to besides localhost, its addresses and the machine's name")
        ->delimiter(',');
    cmd->add_option("--allowed-origins", config.allowed_origins,
                    "Origins (https://host[:port], comma-separated, or *) that may open streams; "
                    "default: the request's own host and localhost")
        ->delimiter(',');
    cmd->add_option("--trusted-proxies", config.trusted_proxies,
                    "Proxy addresses (comma-separated) whose X-Real-IP / X-Forwarded-For name the client")
        ->delimiter(',')
        ->check(address_check());
}

}  // namespace

Command add_serve(CLI::App& app) {
    auto config = std::make_shared<ServerConfig>();
    auto* cmd = app.add_subcommand("serve", "Serve the browser client and stream the scenes over WebSocket");
    cmd->add_option("--host", config->host, "Address to listen on")->capture_default_str();
    cmd->add_option("--port", config->port, "Port for HTTP and WebSocket")->check(CLI::Range(1, 65535))->capture_default_str();
    cmd->add_option("--scenes", config->scenes, "Folder of scene files (searched recursively)")->capture_default_str();
    cmd->add_option("--web", config->web, "The built client (web/dist)")->capture_default_str();
    cmd->add_option("--default-scene", config->default_scene, "Scene id new rooms start with")->capture_default_str();
    add_stream_options(cmd, *config);
    add_network_options(cmd, *config);
    // Every option can come from the environment, BOLYAI_ and its name (--max-width: BOLYAI_MAX_WIDTH);
    // a flag on the command line wins over the variable.
    for (CLI::Option* option : cmd->get_options()) {
        if (option->get_lnames().empty() || option->get_lnames().front() == "help") continue;
        std::string name = "BOLYAI_" + option->get_lnames().front();
        for (char& c : name) c = c == '-' ? '_' : char(std::toupper(static_cast<unsigned char>(c)));
        option->envname(name);
    }
    return {cmd, [config] { return run_server(*config); }};
}

}  // namespace bolyai
