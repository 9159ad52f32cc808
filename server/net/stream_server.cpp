#include "net/stream_server.h"

#include <cmath>
#include <utility>
#include <vector>

#include "stream/colour_text.h"

namespace bolyai {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// An ack is never longer: {"type": "ack", "frame": 4294967295} with room to spare.
constexpr std::size_t kLongestAck = 64;
// After this many bad messages a connection is closed.
constexpr int kMaxBadMessages = 20;

}  // namespace

StreamServer::StreamServer(const ServerConfig& config, const SceneCatalog& catalog, RoomRegistry& rooms, HttpService& http,
                           AddressCounts& counts)
    : config_(config), instance_(instance_id_of(config)), catalog_(catalog), rooms_(rooms), http_(http), counts_(counts),
      scheduler_(config.frames, [this](FrameResult result) {
          loop_->defer([this, result = std::move(result)]() mutable { frame_done(std::move(result)); });
      }) {}

void StreamServer::attach(uWS::App& app) {
    app_ = &app;
    loop_ = uWS::Loop::get();
    app.ws<ViewerConnection>(
        "/ws",
        {
            .compression = uWS::DISABLED,
            // Above our own limit, so that an oversized message gets an error and close code
            // 1009; beyond this, the layer just drops the connection.
            .maxPayloadLength = unsigned(protocol::kMaxMessageBytes * 16),
            .idleTimeout = 60,
            // Beyond this a socket's messages are dropped, and close_out_of_bounds() closes it.
            .maxBackpressure = kMaxBacklogBytes,
            .closeOnBackpressureLimit = false,
            .resetIdleTimeoutOnSend = false,
            .sendPingsAutomatically = true,
            .maxLifetime = 0,
            .upgrade = [this](HttpService::Response* response, uWS::HttpRequest* request,
                              us_socket_context_t* context) { upgrade(response, request, context); },
            .open = [this](ViewerSocket* socket) { open(socket); },
            .message = [this](ViewerSocket* socket, std::string_view text, uWS::OpCode opcode) { receive(socket, text, opcode); },
            .dropped = nullptr,
            .drain = [this](ViewerSocket* socket) { schedule(*socket); },
            // Answered by the layer; counted here, so that pings flood no more than messages do.
            .ping = [this](ViewerSocket* socket, std::string_view) { within_rate(*socket); },
            .pong = nullptr,
            .subscription = nullptr,
            .close = [this](ViewerSocket* socket, int, std::string_view) { closed(socket); },
        });
}

std::string StreamServer::topic_of(const std::string& room) { return "room/" + room; }

// ---- connections ----

// Before a WebSocket opens: the Host, HTTP/1.1, the Origin allow-list, the room named in the
// URL, and the per-address limit. A refusal is a plain HTTP answer saying why.
void StreamServer::upgrade(HttpService::Response* response, uWS::HttpRequest* request, us_socket_context_t* context) {
    if (!http_.host_admitted(response, request)) return;
    if (request->isAncient()) return http_.answer(response, "400 Bad Request", "WebSockets need HTTP/1.1\n", false, true);
    std::string_view origin = request->getHeader("origin");
    if (!origin_allowed(origin, request->getHeader("host"), config_.allowed_origins))
        return http_.answer(response, "403 Forbidden",
                            "origin '" + std::string(origin.substr(0, 255)) + "' may not open a stream here (--allowed-origins)\n");
    std::string room(request->getQuery("room"));
    if (!room.empty() && !protocol::is_valid_name(room))
        return http_.answer(response, "400 Bad Request", "/ws?room= must be 1-64 characters of A-Z a-z 0-9 _ -\n");
    std::string address = client_address(address_text(response->getRemoteAddress()), request->getHeader("x-real-ip"),
                                         request->getHeader("x-forwarded-for"), config_.trusted_proxies);
    if (!http_.hand_over(response, address)) return;
    ViewerConnection viewer;
    viewer.address = std::move(address);
    viewer.url_room = std::move(room);
    viewer.rate = MessageRate(config_.messages_per_second, config_.message_burst);
    response->template upgrade<ViewerConnection>(std::move(viewer), request->getHeader("sec-websocket-key"),
                                                 request->getHeader("sec-websocket-protocol"),
                                                 request->getHeader("sec-websocket-extensions"), context);
}

void StreamServer::open(ViewerSocket* socket) {
    if (int(viewers_.size()) >= config_.max_viewers) {
        send(*socket, protocol::error_message("server_full", "the server has its maximum of viewers"));
        socket->end(protocol::kCloseFull, "server full");
        return;
    }
    ViewerConnection& viewer = *socket->getUserData();
    viewer.id = next_viewer_++;
    viewer.opened = Clock::now();
    viewers_[viewer.id] = socket;
}

void StreamServer::closed(ViewerSocket* socket) {
    ViewerConnection& viewer = *socket->getUserData();
    counts_.remove(viewer.address);
    if (viewer.id == 0) return;  // turned away at open
    viewers_.erase(viewer.id);
    scheduler_.forget(viewer.id);
    if (viewer.room.empty()) return;
    const std::string room = std::exchange(viewer.room, "");
    leave_room(viewer.id, room);
}

ViewerSocket* StreamServer::find(int viewer) const {
    auto found = viewers_.find(viewer);
    return found == viewers_.end() ? nullptr : found->second;
}

void StreamServer::receive(ViewerSocket* socket, std::string_view text, uWS::OpCode opcode) {
    ViewerConnection& viewer = *socket->getUserData();
    if (viewer.id == 0) return;
    // Acks are flow control, not chatter: a viewer acks every frame, hundreds a second at small
    // sizes. One that lets a frame go is neither dropped for the rate nor counted in it. Only
    // short messages can be acks; longer ones meet the rate limit before they are parsed.
    if (opcode == uWS::OpCode::TEXT && text.size() <= kLongestAck) {
        auto parsed = protocol::parse_client_message(text);
        auto* message = std::get_if<protocol::ClientMessage>(&parsed);
        auto* ack = message ? std::get_if<protocol::Ack>(message) : nullptr;
        if (ack && viewer.stream.released_by(ack->frame)) return handle(*socket, *ack);
        if (within_rate(*socket)) dispatch(*socket, std::move(parsed));
        return;
    }
    if (!within_rate(*socket)) return;
    if (opcode != uWS::OpCode::TEXT) return reject(*socket, "bad_message", "expected text messages (JSON)");
    if (text.size() > protocol::kMaxMessageBytes) {
        send(*socket, protocol::error_message("too_large", "messages may be 64 KiB at most"));
        socket->end(protocol::kCloseTooLarge, "message too large");
        return;
    }
    dispatch(*socket, protocol::parse_client_message(text));
}

bool StreamServer::within_rate(ViewerSocket& socket) {
    switch (socket.getUserData()->rate.admit()) {
        case MessageRate::Verdict::Accept: return true;
        case MessageRate::Verdict::Warn: send(socket, protocol::error_message("rate_limited", "too many messages; slow down")); break;
        case MessageRate::Verdict::Drop: break;
        case MessageRate::Verdict::Close: socket.end(protocol::kCloseFlooding, "flooding"); break;
    }
    return false;
}

void StreamServer::send(ViewerSocket& socket, const json& message) { socket.send(message.dump(), uWS::OpCode::TEXT); }

void StreamServer::reject(ViewerSocket& socket, const std::string& code, const std::string& message) {
    send(socket, protocol::error_message(code, message));
    if (++socket.getUserData()->bad_messages > kMaxBadMessages) socket.end(protocol::kCloseTooManyBadMessages, "too many bad messages");
}

void StreamServer::close_out_of_bounds() {
    auto now = Clock::now();
    std::vector<ViewerSocket*> unread, unjoined;
    for (const auto& [id, socket] : viewers_) {
        const ViewerConnection& viewer = *socket->getUserData();
        if (socket->getBufferedAmount() > kMaxBacklogBytes)
            unread.push_back(socket);
        else if (viewer.room.empty() && std::chrono::duration<double>(now - viewer.opened).count() > kJoinDeadlineSeconds)
            unjoined.push_back(socket);
    }
    for (ViewerSocket* socket : unjoined) socket->end(protocol::kCloseNotJoined, "no room joined within 10 s of opening");
    for (ViewerSocket* socket : unread) socket->close();  // a close frame would not be read either
}

void StreamServer::close_all() {
    std::vector<ViewerSocket*> sockets;
    for (const auto& [id, socket] : viewers_) sockets.push_back(socket);
    for (ViewerSocket* socket : sockets) socket->end(1001, "server shutting down");
}

json StreamServer::health() const {
    return {{"status", "ok"}, {"instance", instance_}, {"viewers", viewers_.size()}, {"rooms", rooms_.size()}};
}

// ---- rooms, frames, news ----

double StreamServer::now() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

void StreamServer::tick() {
    apply_scene_news();
    rooms_.for_each([&](const std::string&, LiveRoom& live) {
        advance(live);
        send_due_news(live);
    });
    close_out_of_bounds();
    if (now() - last_stats_ >= 1) {
        last_stats_ = now();
        send_stats();
    }
}

void StreamServer::advance(LiveRoom& live) {
    Room& room = live.room;
    room.tick(now());
    for (int id : room.viewer_ids()) {
        ViewerSocket* socket = find(id);
        if (!socket) continue;
        if (room.take_changed(id) || room.any_changed_last_tick()) socket->getUserData()->stream.changed();
        scheduler_.schedule(*socket, live);
    }
}

// The creator's lock goes with it: nobody else could lift it.
void StreamServer::leave_room(int viewer, const std::string& room) {
    rooms_.leave(viewer, room);
    LiveRoom* live = rooms_.find(room);
    if (!live) return;
    if (live->creator == viewer) live->locked = false;
    tell_room(*live);
}

void StreamServer::frame_done(FrameResult result) {
    ViewerSocket* socket = find(result.viewer);
    if (!socket) return;  // gone while its frame was rendered
    scheduler_.deliver(*socket, std::move(result), now());
    schedule(*socket);
}

void StreamServer::schedule(ViewerSocket& socket) {
    if (LiveRoom* live = room_of(socket)) scheduler_.schedule(socket, *live);
}

std::string StreamServer::name_of(int viewer) const {
    ViewerSocket* socket = find(viewer);
    return socket ? socket->getUserData()->name : std::string();
}

json StreamServer::room_news(const LiveRoom& live) const {
    const Room& room = live.room;
    json viewers = json::array();
    for (int id : room.viewer_ids())
        viewers.push_back({{"id", id}, {"scale", room.body(id).scale}, {"name", name_of(id)}, {"colour", srgb_hex(viewer_colour(id))}});
    const CatalogEntry* entry = catalog_.find(room.scene_id());
    return {{"type", "room"},
            {"room", room.name()},
            {"scene", room.scene_id()},
            {"scene_name", entry ? entry->name : room.scene_id()},
            {"viewers", viewers},
            {"creator", live.creator},
            {"locked", live.locked},
            {"chosen_by", live.scene_chosen_by},
            {"chosen_by_name", name_of(live.scene_chosen_by)}};
}

void StreamServer::tell_room(LiveRoom& live) {
    live.news_waiting = true;
    send_due_news(live);
}

void StreamServer::send_due_news(LiveRoom& live) {
    if (!live.news_waiting || now() - live.last_news < LiveRoom::kNewsInterval) return;
    live.news_waiting = false;
    live.last_news = now();
    app_->publish(topic_of(live.room.name()), room_news(live).dump(), uWS::OpCode::TEXT);
}

// Loads that finished: rooms that switched tell their members, a scene that failed tells the
// viewer who chose it, and the room keeps what it shows.
void StreamServer::apply_scene_news() {
    for (const RoomRegistry::SceneNews& news : rooms_.collect_loads()) {
        if (!news.switched) {
            if (ViewerSocket* asker = find(news.asked_by)) send(*asker, protocol::error_message("scene_failed", news.error));
            continue;
        }
        if (LiveRoom* live = rooms_.find(news.room)) tell_room(*live);
    }
}

void StreamServer::send_stats() {
    for (const auto& [id, socket] : viewers_) {
        ViewerConnection& viewer = *socket->getUserData();
        const LiveRoom* live = room_of(*socket);
        if (!live) continue;
        const BodyState& body = live->room.body(id);
        const glm::dvec3 position = body.eye + live->room.world().scene.anchor;  // in the file's coordinates
        // The way the body faces, as the yaw of a pose (a `place`, a shared link) gives it.
        const glm::dvec3 forward = body.frame * glm::dvec3(0, 0, -1);
        const double yaw_deg = glm::degrees(std::atan2(-forward.x, -forward.z));
        ViewStream& stream = viewer.stream;
        send(*socket, {{"type", "stats"},
                       {"position", {position.x, position.y, position.z}},
                       {"yaw_deg", yaw_deg},
                       {"pitch_deg", body.pitch_deg},
                       {"scale", body.scale},
                       {"mode", body.mode == MoveMode::Fly ? "fly" : "walk"},
                       {"shading", stream.phong ? "phong" : "lambert"},
                       {"render_ms", stream.render_ms},
                       {"encode_ms", stream.encode_ms},
                       {"frames", stream.frames_this_second},
                       {"render_scale", stream.width ? double(stream.image_width) / stream.width : 1.0},
                       {"jpeg_quality", stream.auto_quality ? stream.adaptive.level().jpeg_quality
                                                            : stream.jpeg_quality.value_or(scheduler_.policy().jpeg_quality)},
                       {"link_bytes_per_second", stream.adaptive.link_bytes_per_second()},
                       {"viewers", live->room.size()}});
        stream.frames_this_second = 0;
    }
}

}  // namespace bolyai
