#include "net/server.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <thread>

#include <unistd.h>

#include <App.h>

#include "net/admission.h"
#include "net/frame_worker.h"
#include "net/protocol.h"
#include "net/static_files.h"
#include "sim/room.h"

namespace bolyai {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop_requested{false};

void request_stop(int) { g_stop_requested = true; }

struct SocketData {
    int viewer = 0;
    std::string address;   // the client's, for the per-address limit
    std::string url_room;  // from /ws?room=NAME, empty without one
};
using Socket = uWS::WebSocket<false, true, SocketData>;

// A viewer allowed this many unacknowledged frames: enough to keep the pipe full, few enough
// that a slow viewer's queue cannot grow.
constexpr int kMaxFramesInFlight = 2;
// A socket holding more unsent bytes than this is not sent another frame yet.
constexpr unsigned kMaxBufferedBytes = 1 << 20;
// After this many bad messages a connection is closed.
constexpr int kMaxBadMessages = 20;
// Over the rate limit this long, a connection is closed as flooding.
constexpr double kFloodSeconds = 2;

struct Session {
    Socket* socket = nullptr;
    bool greeted = false;
    std::string room;      // empty until joined
    std::string url_room;  // a connection opened for a room (proxies route on it) joins only that one
    int width = 0, height = 0;
    bool phong = true;
    // Frames: the view's version counts changes; a frame shows one version.
    std::uint64_t version = 1, shown_version = 0;  // shown: of the last image rendered
    int samples_accumulated = 0;                    // in that image
    bool job_pending = false;
    std::shared_ptr<std::atomic<bool>> abandon_refinement;  // of the pending job, if a refinement step
    std::uint32_t last_frame_id = 0, last_acked_id = 0;
    std::shared_ptr<std::vector<glm::vec3>> sums = std::make_shared<std::vector<glm::vec3>>();
    // Abuse control.
    int bad_messages = 0;
    double tokens = 0;
    Clock::time_point last_refill = Clock::now(), flooding_since{}, last_rejected{};
    bool flooding = false;
    // Stats of the last second.
    int frames_this_second = 0;
    double render_ms = 0, encode_ms = 0;
};

class StreamServer {
public:
    StreamServer(const ServerConfig& config, SceneCatalog catalog)
        : config_(config), catalog_(std::move(catalog)), files_(config.web), instance_(instance_id_of(config)),
          start_(Clock::now()),
          worker_([this](FrameResult result) {
              loop_->defer([this, result = std::move(result)]() mutable { deliver(std::move(result)); });
          }) {}

    int run() {
        loop_ = uWS::Loop::get();
        auto default_scene = catalog_.load(config_.default_scene);
        if (!default_scene) {
            std::fprintf(stderr, "default scene '%s': %s\n", config_.default_scene.c_str(), default_scene.error().c_str());
            return 1;
        }
        uWS::App app;
        app.get("/healthz", [this](auto* response, auto*) { serve_health(response); });
        app.get("/*", [this](auto* response, auto* request) { serve_file(response, request->getUrl()); });
        app.ws<SocketData>("/ws", {
                                      .compression = uWS::DISABLED,
                                      // Above our own limit, so that an oversized message gets an error
                                      // and close code 1009; beyond this, the layer just drops the connection.
                                      .maxPayloadLength = unsigned(protocol::kMaxMessageBytes * 16),
                                      .idleTimeout = 60,
                                      .maxBackpressure = 64u << 20,  // we pace frames ourselves
                                      .closeOnBackpressureLimit = false,
                                      .resetIdleTimeoutOnSend = false,
                                      .sendPingsAutomatically = true,
                                      .maxLifetime = 0,
                                      .upgrade = [this](auto* response, auto* request, us_socket_context_t* context) {
                                          upgrade(response, request, context);
                                      },
                                      .open = [this](Socket* socket) { open(socket); },
                                      .message = [this](Socket* socket, std::string_view text,
                                                        uWS::OpCode opcode) { receive(socket, text, opcode); },
                                      .dropped = nullptr,
                                      .drain = [this](Socket* socket) { schedule(socket->getUserData()->viewer); },
                                      .ping = nullptr,
                                      .pong = nullptr,
                                      .subscription = nullptr,
                                      .close = [this](Socket* socket, int, std::string_view) { close(socket); },
                                  });
        bool listening = false;
        app.listen(config_.host, config_.port, [&](us_listen_socket_t* socket) {
            listen_socket_ = socket;
            listening = socket != nullptr;
        });
        if (!listening) {
            std::fprintf(stderr, "cannot listen on %s:%d (in use, or not allowed)\n", config_.host.c_str(), config_.port);
            return 1;
        }
        std::printf("Bolyai (instance %s) is serving %s on http://%s:%d/\n", instance_.c_str(), config_.web.c_str(),
                    config_.host.c_str(), config_.port);
        std::fflush(stdout);
        start_timer();
        app.run();
        return 0;
    }

private:
    // ---- HTTP ----
    template <typename Response>
    void serve_file(Response* response, std::string_view url) {
        auto file = files_.get(url);
        if (!file) return refuse(response, "404 Not Found", "not found\n");
        response->writeHeader("X-Bolyai-Instance", instance_)
            ->writeHeader("Content-Type", file->content_type)
            ->writeHeader("X-Content-Type-Options", "nosniff")
            ->writeHeader("Cache-Control", "no-cache")
            ->end(file->content);
    }

    // For load balancers and container health checks: answers while the event loop runs.
    template <typename Response>
    void serve_health(Response* response) {
        json health = {{"status", "ok"}, {"instance", instance_}, {"viewers", sessions_.size()}, {"rooms", rooms_.size()}};
        response->writeHeader("X-Bolyai-Instance", instance_)
            ->writeHeader("Content-Type", "application/json")
            ->writeHeader("Cache-Control", "no-store")
            ->end(health.dump() + "\n");
    }

    template <typename Response>
    void refuse(Response* response, std::string_view status, std::string_view reason) {
        response->writeStatus(status)
            ->writeHeader("X-Bolyai-Instance", instance_)
            ->writeHeader("Content-Type", "text/plain")
            ->end(reason);
    }

    // ---- connections ----
    // Before a WebSocket opens: the Origin allow-list, the room named in the URL, and the
    // per-address limit. A refusal is a plain HTTP answer saying why.
    template <typename Response>
    void upgrade(Response* response, uWS::HttpRequest* request, us_socket_context_t* context) {
        std::string_view origin = request->getHeader("origin");
        if (!origin_allowed(origin, request->getHeader("host"), config_.allowed_origins))
            return refuse(response, "403 Forbidden",
                          "origin '" + std::string(origin) + "' may not open a stream here (--allowed-origins)\n");
        std::string room(request->getQuery("room"));
        if (!room.empty() && !protocol::is_valid_name(room))
            return refuse(response, "400 Bad Request", "/ws?room= must be 1-64 characters of A-Z a-z 0-9 _ -\n");
        std::string address = client_address(address_text(response->getRemoteAddress()), request->getHeader("x-real-ip"),
                                             request->getHeader("x-forwarded-for"), config_.trusted_proxies);
        if (addresses_.count(address) >= config_.max_connections_per_address)
            return refuse(response, "429 Too Many Requests",
                          address + " already has " + std::to_string(config_.max_connections_per_address) +
                              " connections open, the most one address may have (--max-connections-per-address)\n");
        response->template upgrade<SocketData>({.viewer = 0, .address = std::move(address), .url_room = std::move(room)},
                                               request->getHeader("sec-websocket-key"),
                                               request->getHeader("sec-websocket-protocol"),
                                               request->getHeader("sec-websocket-extensions"), context);
    }

    void open(Socket* socket) {
        addresses_.add(socket->getUserData()->address);  // counted until close, whatever happens next
        if (int(sessions_.size()) >= config_.max_viewers) {
            send(socket, protocol::error_message("server_full", "the server has its maximum of viewers"));
            socket->end(protocol::kCloseFull, "server full");
            return;
        }
        int viewer = next_viewer_++;
        socket->getUserData()->viewer = viewer;
        Session& session = sessions_[viewer];
        session.socket = socket;
        session.url_room = socket->getUserData()->url_room;
        session.tokens = config_.message_burst;
    }

    void close(Socket* socket) {
        addresses_.remove(socket->getUserData()->address);
        int viewer = socket->getUserData()->viewer;
        auto found = sessions_.find(viewer);
        if (found == sessions_.end()) return;
        leave_room(viewer, found->second);
        sessions_.erase(found);
    }

    void send(Socket* socket, const json& message) { socket->send(message.dump(), uWS::OpCode::TEXT); }

    void reject(Session& session, const std::string& code, const std::string& message) {
        send(session.socket, protocol::error_message(code, message));
        if (++session.bad_messages > kMaxBadMessages) session.socket->end(protocol::kCloseTooManyBadMessages, "too many bad messages");
    }

    // Token bucket; false while over the limit. Persistent flooding closes the connection.
    bool within_rate(Session& session) {
        auto now = Clock::now();
        double elapsed = std::chrono::duration<double>(now - session.last_refill).count();
        session.last_refill = now;
        session.tokens = std::min(config_.message_burst, session.tokens + elapsed * config_.messages_per_second);
        auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
        // A quiet second ends a flood; until then, refills between bursts do not.
        if (session.flooding && seconds(now - session.last_rejected) > 1) session.flooding = false;
        if (session.tokens >= 1) {
            session.tokens -= 1;
            return true;
        }
        session.last_rejected = now;
        if (!session.flooding) {
            session.flooding = true;
            session.flooding_since = now;
            send(session.socket, protocol::error_message("rate_limited", "too many messages; slow down"));
        } else if (seconds(now - session.flooding_since) > kFloodSeconds) {
            session.socket->end(protocol::kCloseFlooding, "flooding");
        }
        return false;
    }

    void receive(Socket* socket, std::string_view text, uWS::OpCode opcode) {
        auto found = sessions_.find(socket->getUserData()->viewer);
        if (found == sessions_.end()) return;
        Session& session = found->second;
        int viewer = found->first;
        if (!within_rate(session)) return;
        if (opcode != uWS::OpCode::TEXT) return reject(session, "bad_message", "expected text messages (JSON)");
        if (text.size() > protocol::kMaxMessageBytes) {
            send(session.socket, protocol::error_message("too_large", "messages may be 64 KiB at most"));
            session.socket->end(protocol::kCloseTooLarge, "message too large");
            return;
        }
        auto parsed = protocol::parse_client_message(text);
        if (auto* error = std::get_if<protocol::ParseError>(&parsed)) return reject(session, error->code, error->message);
        const auto& message = std::get<protocol::ClientMessage>(parsed);
        if (!session.greeted && !std::holds_alternative<protocol::Hello>(message))
            return reject(session, "not_ready", "send hello first");
        std::visit([&](const auto& m) { handle(viewer, session, m); }, message);
    }

    void handle(int viewer, Session& session, const protocol::Hello& hello) {
        if (hello.protocol != protocol::kVersion) {
            send(session.socket, protocol::error_message("version_mismatch", "this server speaks protocol " +
                                                                                  std::to_string(protocol::kVersion) +
                                                                                  ", the client " + std::to_string(hello.protocol)));
            session.socket->end(protocol::kCloseVersionMismatch, "protocol version mismatch");
            return;
        }
        session.greeted = true;
        send(session.socket, {{"type", "welcome"},
                              {"protocol", protocol::kVersion},
                              {"viewer", viewer},
                              {"instance", instance_},
                              {"max_width", config_.max_width},
                              {"max_height", config_.max_height},
                              {"tick_hz", 1000.0 / tick_interval_ms()}});
        json scenes = json::array();
        for (const auto& entry : catalog_.entries())
            scenes.push_back({{"id", entry.id}, {"name", entry.name}, {"key", entry.key},
                              {"description", entry.description}, {"hint", entry.hint}});
        send(session.socket, {{"type", "scenes"}, {"scenes", scenes}});
    }

    void handle(int viewer, Session& session, const protocol::Join& join) {
        if (!session.url_room.empty() && join.room != session.url_room)
            return reject(session, "bad_message",
                          "this connection was opened for room '" + session.url_room + "' (/ws?room=" + session.url_room +
                              "); open a new one to join '" + join.room + "'");
        if (!join.scene.empty() && !catalog_.find(join.scene))
            return reject(session, "unknown_scene", "no scene '" + join.scene + "' in the catalog");
        auto room = rooms_.find(join.room);
        if (room == rooms_.end()) {
            if (int(rooms_.size()) >= config_.max_rooms) {
                send(session.socket, protocol::error_message("server_full", "the server has its maximum of rooms"));
                return;
            }
        } else if (int(room->second.size()) >= config_.max_viewers_per_room && !room->second.contains(viewer)) {
            send(session.socket, protocol::error_message("room_full", "room '" + join.room + "' is full"));
            session.socket->end(protocol::kCloseFull, "room full");
            return;
        }
        leave_room(viewer, session);
        if (room == rooms_.end()) {
            // A new room shows the default scene (always loaded) and switches once the asked one is ready.
            auto loaded = catalog_.load(config_.default_scene).value();
            room = rooms_.try_emplace(join.room, join.room, world_of(loaded)).first;
            room_scenes_[join.room] = loaded;
            room->second.set_scene_id(config_.default_scene);
            room->second.tick(seconds_since_start());
            if (!join.scene.empty() && join.scene != config_.default_scene) switch_scene(join.room, join.scene, viewer);
        }
        room->second.add(viewer);
        session.room = join.room;
        session.version++;
        broadcast_room(room->second);
    }

    void handle(int, Session& session, const protocol::View& view) {
        double width = view.width * view.dpr, height = view.height * view.dpr;
        // Fit inside the limits keeping the aspect ratio; 16 pixels at the least.
        double shrink = std::min({1.0, config_.max_width / width, config_.max_height / height});
        session.width = std::max(16, int(width * shrink));
        session.height = std::max(16, int(height * shrink));
        session.version++;
    }

    void handle(int viewer, Session& session, const protocol::Input& input) {
        if (session.room.empty()) return reject(session, "not_ready", "join a room first");
        std::vector<InputEvent> events = input.events;
        Room& room = rooms_.at(session.room);
        room.queue_input(viewer, input.seq, std::move(events));
        // Applied now rather than at the next tick: a tick boundary anywhere gives the same motion,
        // and the frame showing it can start at once.
        advance_room(room, seconds_since_start());
    }

    void handle(int, Session& session, const protocol::SetShading& shading) {
        session.phong = shading.phong;
        session.version++;
    }

    void handle(int viewer, Session& session, const protocol::Reset&) {
        if (session.room.empty()) return reject(session, "not_ready", "join a room first");
        rooms_.at(session.room).reset(viewer);
    }

    void handle(int viewer, Session& session, const protocol::SelectScene& select) {
        if (session.room.empty()) return reject(session, "not_ready", "join a room first");
        if (!catalog_.find(select.scene)) return reject(session, "unknown_scene", "no scene '" + select.scene + "' in the catalog");
        switch_scene(session.room, select.scene, viewer);
    }

    void handle(int, Session& session, const protocol::Ack& ack) {
        if (ack.frame <= session.last_frame_id) session.last_acked_id = std::max(session.last_acked_id, ack.frame);
    }

    // ---- rooms ----
    void leave_room(int viewer, Session& session) {
        if (session.room.empty()) return;
        auto room = rooms_.find(session.room);
        session.room.clear();
        if (room == rooms_.end()) return;
        room->second.remove(viewer);
        if (room->second.size() == 0) {
            room_scenes_.erase(room->first);
            rooms_.erase(room);
        } else {
            broadcast_room(room->second);
        }
    }

    void broadcast_room(const Room& room) {
        json viewers = json::array();
        for (int id : room.viewer_ids()) viewers.push_back({{"id", id}, {"scale", room.body(id).scale}});
        const CatalogEntry* entry = catalog_.find(room.scene_id());
        json message = {{"type", "room"},
                        {"room", room.name()},
                        {"scene", room.scene_id()},
                        {"scene_name", entry ? entry->name : room.scene_id()},
                        {"viewers", viewers}};
        for (int id : room.viewer_ids())
            if (auto session = sessions_.find(id); session != sessions_.end()) send(session->second.socket, message);
    }

    // Loads off the network thread (a first load takes a while); a scene that fails to load
    // leaves the room as it was and tells the viewer who asked.
    void switch_scene(const std::string& room_name, const std::string& scene_id, int asked_by) {
        std::thread([this, room_name, scene_id, asked_by] {
            auto loaded = catalog_.load(scene_id);
            loop_->defer([this, room_name, scene_id, asked_by, loaded = std::move(loaded)]() mutable {
                auto room = rooms_.find(room_name);
                if (!loaded) {
                    if (auto session = sessions_.find(asked_by); session != sessions_.end())
                        send(session->second.socket, protocol::error_message("scene_failed", loaded.error()));
                    return;
                }
                if (room == rooms_.end()) return;
                room->second.switch_scene(world_of(loaded.value()), scene_id);
                room_scenes_[room_name] = loaded.value();
                broadcast_room(room->second);
            });
        }).detach();
    }

    // ---- ticks and frames ----
    double seconds_since_start() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

    void start_timer() {
        timer_ = us_create_timer(reinterpret_cast<us_loop_t*>(loop_), 0, sizeof(StreamServer*));
        *static_cast<StreamServer**>(us_timer_ext(timer_)) = this;
        us_timer_set(
            timer_, [](us_timer_t* timer) { (*static_cast<StreamServer**>(us_timer_ext(timer)))->tick(); },
            tick_interval_ms(), tick_interval_ms());
    }

    // Timers count whole milliseconds: 120 Hz runs as 125 Hz. Movement does not depend on it
    // (each tick moves bodies by the time that really passed).
    int tick_interval_ms() const { return std::max(1, int(1000.0 / config_.tick_hz + 0.5)); }

    // Moves the room's bodies on to the given time; views that changed get frames.
    void advance_room(Room& room, double now) {
        room.tick(now);
        for (int viewer : room.viewer_ids()) {
            auto session = sessions_.find(viewer);
            if (session == sessions_.end()) continue;
            if (room.take_changed(viewer) || room.any_changed_last_tick()) {
                session->second.version++;
                // Refining a view that has changed is wasted work the new frame would wait behind.
                if (session->second.abandon_refinement) session->second.abandon_refinement->store(true);
            }
            schedule(viewer);
        }
    }

    void tick() {
        if (g_stop_requested) return shutdown();
        double now = seconds_since_start();
        for (auto& [name, room] : rooms_) advance_room(room, now);
        if (now - last_stats_ >= 1) {
            last_stats_ = now;
            send_stats();
        }
    }

    void schedule(int viewer) {
        auto found = sessions_.find(viewer);
        if (found == sessions_.end()) return;
        Session& session = found->second;
        if (session.room.empty() || session.width == 0 || session.job_pending) return;
        if (int(session.last_frame_id - session.last_acked_id) >= kMaxFramesInFlight) return;
        if (session.socket->getBufferedAmount() > kMaxBufferedBytes) return;
        bool fresh = session.version != session.shown_version;
        if (!fresh && session.samples_accumulated >= config_.refine_samples) return;  // still and converged: send nothing

        Room& room = rooms_.at(session.room);
        const BodyState& body = room.body(viewer);
        FrameJob job;
        job.viewer = viewer;
        job.version = session.version;
        job.scene = room_scenes_.at(session.room);
        job.camera.position = body.eye;
        job.camera.orientation = body.view();
        job.camera.fov_deg = room.world().scene.fov_deg;
        job.settings.width = session.width;
        job.settings.height = session.height;
        job.settings.shading = session.phong ? Shading::Phong : Shading::Lambert;
        job.avatars = room.avatars_seen_by(viewer);
        // Refinement adds one sample per pixel per job, so new input never waits behind more than
        // one image's work; it is sent at 2, 4, 8, ... samples and at the limit.
        job.first_sample = fresh ? 0 : session.samples_accumulated;
        job.samples = 1;
        job.encoding = {config_.jpeg_quality, config_.final_jpeg_quality, config_.refine_samples};
        job.encode = fresh || job.encoding.is_sent(job.first_sample + 1);
        // A fresh image is written over the viewer's own buffer (the frame worker lets go of it
        // before delivering), not into new pages faulted in one by one; anew only if still shared.
        if (fresh && (!session.sums || session.sums.use_count() > 1)) session.sums = std::make_shared<std::vector<glm::vec3>>();
        job.sums = session.sums;
        job.header.last_input_seq = room.last_input_seq(viewer);
        session.abandon_refinement = fresh ? nullptr : std::make_shared<std::atomic<bool>>(false);
        job.abandon = session.abandon_refinement;
        session.job_pending = true;
        worker_.submit(std::move(job));
    }

    void deliver(FrameResult result) {
        auto found = sessions_.find(result.viewer);
        if (found == sessions_.end()) return;  // gone while its frame was rendered
        Session& session = found->second;
        session.job_pending = false;
        session.abandon_refinement = nullptr;
        if (result.abandoned) return schedule(result.viewer);  // the changed view's frame, now
        session.shown_version = result.version;
        session.samples_accumulated = result.samples;
        if (!result.message.empty()) {
            // Numbered when sent, so that steps not sent leave no gaps to wait for.
            std::uint32_t id = ++session.last_frame_id;
            for (int i = 0; i < 4; ++i) result.message[8 + i] = std::uint8_t(id >> (8 * i));
            session.socket->send(std::string_view(reinterpret_cast<const char*>(result.message.data()), result.message.size()),
                                 uWS::OpCode::BINARY);
            worker_.recycle(std::move(result.message));  // sent: the socket has its own copy
            session.frames_this_second++;
            session.render_ms = result.render_ms;
            session.encode_ms = result.encode_ms;
        }
        schedule(result.viewer);
    }

    void send_stats() {
        for (auto& [viewer, session] : sessions_) {
            if (session.room.empty()) continue;
            const Room& room = rooms_.at(session.room);
            const BodyState& body = room.body(viewer);
            const glm::dvec3 position = body.eye + room.world().scene.anchor;  // in the file's coordinates
            send(session.socket, {{"type", "stats"},
                                  {"position", {position.x, position.y, position.z}},
                                  {"scale", body.scale},
                                  {"mode", body.mode == MoveMode::Fly ? "fly" : "walk"},
                                  {"shading", session.phong ? "phong" : "lambert"},
                                  {"render_ms", session.render_ms},
                                  {"encode_ms", session.encode_ms},
                                  {"frames", session.frames_this_second},
                                  {"viewers", room.size()}});
            session.frames_this_second = 0;
        }
    }

    void shutdown() {
        if (timer_) {
            us_timer_close(timer_);
            timer_ = nullptr;
        }
        if (listen_socket_) {
            us_listen_socket_close(0, listen_socket_);
            listen_socket_ = nullptr;
        }
        std::vector<Socket*> sockets;
        for (auto& [viewer, session] : sessions_) sockets.push_back(session.socket);
        for (Socket* socket : sockets) socket->end(1001, "server shutting down");
    }

    ServerConfig config_;
    SceneCatalog catalog_;
    StaticFiles files_;
    std::string instance_;
    Clock::time_point start_;
    uWS::Loop* loop_ = nullptr;
    us_listen_socket_t* listen_socket_ = nullptr;
    us_timer_t* timer_ = nullptr;
    std::map<int, Session> sessions_;
    AddressCounts addresses_;
    std::map<std::string, Room> rooms_;
    std::map<std::string, std::shared_ptr<const LoadedScene>> room_scenes_;  // what each room's frames render
    int next_viewer_ = 1;
    double last_stats_ = 0;
    FrameWorker worker_;  // last: stopped first, before what its deliveries touch
};

}  // namespace

std::string instance_id_of(const ServerConfig& config) {
    if (!config.instance_id.empty()) return config.instance_id;
    char host[256] = {};
    if (gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "bolyai");
    std::string id = std::string(host) + ":" + std::to_string(config.port);
    for (char& c : id)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-' && c != ':') c = '-';
    return id;
}

int run_server(const ServerConfig& config) {
    auto catalog = SceneCatalog::scan(config.scenes);
    if (!catalog) {
        std::fprintf(stderr, "%s\n", catalog.error().c_str());
        return 1;
    }
    if (!catalog->find(config.default_scene)) {
        std::fprintf(stderr, "default scene '%s' is not in %s\n", config.default_scene.c_str(), config.scenes.c_str());
        return 1;
    }
    if (!std::filesystem::is_regular_file(config.web / "index.html"))
        std::fprintf(stderr, "warning: %s has no index.html (build the client: make web)\n", config.web.c_str());
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
    std::signal(SIGPIPE, SIG_IGN);
    StreamServer server(config, std::move(catalog.value()));
    return server.run();
}

}  // namespace bolyai
