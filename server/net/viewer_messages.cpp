// What each client message does (protocol/README.md): the StreamServer's handlers.
#include <algorithm>

#include "net/stream_server.h"

namespace bolyai {

using nlohmann::json;

void StreamServer::dispatch(ViewerSocket& socket, std::variant<protocol::ClientMessage, protocol::ParseError> parsed) {
    if (auto* error = std::get_if<protocol::ParseError>(&parsed)) return reject(socket, error->code, error->message);
    const auto& message = std::get<protocol::ClientMessage>(parsed);
    if (!socket.getUserData()->greeted && !std::holds_alternative<protocol::Hello>(message))
        return reject(socket, "not_ready", "send hello first");
    std::visit([&](const auto& m) { handle(socket, m); }, message);
}

LiveRoom* StreamServer::room_of(ViewerSocket& socket) {
    const std::string& room = socket.getUserData()->room;
    return room.empty() ? nullptr : rooms_.find(room);
}

void StreamServer::handle(ViewerSocket& socket, const protocol::Hello& hello) {
    ViewerConnection& viewer = *socket.getUserData();
    if (viewer.greeted) return reject(socket, "bad_message", "hello: this connection has said hello already");
    if (hello.protocol != protocol::kVersion) {
        send(socket, protocol::error_message("version_mismatch", "this server speaks protocol " + std::to_string(protocol::kVersion) +
                                                                     ", the client " + std::to_string(hello.protocol)));
        socket.end(protocol::kCloseVersionMismatch, "protocol version mismatch");
        return;
    }
    viewer.greeted = true;
    send(socket, {{"type", "welcome"},
                  {"protocol", protocol::kVersion},
                  {"viewer", viewer.id},
                  {"instance", instance_},
                  {"max_width", config_.max_width},
                  {"max_height", config_.max_height},
                  {"tick_hz", 1000.0 / tick_interval_ms(config_)}});
    json scenes = json::array();
    for (const auto& entry : catalog_.entries())
        scenes.push_back({{"id", entry.id}, {"name", entry.name}, {"key", entry.key}, {"description", entry.description},
                          {"hint", entry.hint}});
    send(socket, {{"type", "scenes"}, {"scenes", scenes}});
}

void StreamServer::handle(ViewerSocket& socket, const protocol::Join& join) {
    ViewerConnection& viewer = *socket.getUserData();
    if (!viewer.url_room.empty() && join.room != viewer.url_room)
        return reject(socket, "bad_message",
                      "this connection was opened for room '" + viewer.url_room + "' (/ws?room=" + viewer.url_room +
                          "); open a new one to join '" + join.room + "'");
    if (!join.scene.empty() && !catalog_.find(join.scene))
        return reject(socket, "unknown_scene", "no scene '" + join.scene + "' in the catalog");
    const std::string previous = viewer.room;
    viewer.name = join.name;
    switch (rooms_.join(viewer.id, previous, join.room, join.scene, now())) {
        case RoomRegistry::Join::AlreadyThere:
            // What it asked to see, and to the others its name, which may be new.
            if (LiveRoom* live = room_of(socket)) tell_room(*live);
            return;
        case RoomRegistry::Join::TooManyRooms:
            send(socket, protocol::error_message("server_full", "the server has its maximum of rooms"));
            return;
        case RoomRegistry::Join::RoomFull:
            send(socket, protocol::error_message("room_full", "room '" + join.room + "' is full"));
            socket.end(protocol::kCloseFull, "room full");
            return;
        case RoomRegistry::Join::Joined: break;
    }
    move_to_room(socket, join.room);
    if (LiveRoom* joined = room_of(socket); joined && joined->creator == 0) {
        joined->creator = viewer.id;
        joined->locked = join.locked;
    }
    if (LiveRoom* left = previous.empty() ? nullptr : rooms_.find(previous)) {
        if (left->creator == viewer.id) left->locked = false;  // as when it closes (leave_room)
        tell_room(*left);
    }
    if (LiveRoom* joined = room_of(socket)) tell_room(*joined);
}

// The viewer's news and frames from now on are the room's.
void StreamServer::move_to_room(ViewerSocket& socket, const std::string& room) {
    ViewerConnection& viewer = *socket.getUserData();
    if (!viewer.room.empty()) socket.unsubscribe(topic_of(viewer.room));
    viewer.room = room;
    socket.subscribe(topic_of(room));
    viewer.stream.changed();
}

void StreamServer::handle(ViewerSocket& socket, const protocol::View& view) {
    ViewStream& stream = socket.getUserData()->stream;
    double width = view.width * view.dpr, height = view.height * view.dpr;
    // Fit inside the limits keeping the aspect ratio; 16 pixels at the least.
    double shrink = std::min({1.0, config_.max_width / width, config_.max_height / height});
    stream.width = std::max(16, int(width * shrink));
    stream.height = std::max(16, int(height * shrink));
    stream.changed();
}

void StreamServer::handle(ViewerSocket& socket, const protocol::Input& input) {
    LiveRoom* live = room_of(socket);
    if (!live) return reject(socket, "not_ready", "join a room first");
    live->room.queue_input(socket.getUserData()->id, input.seq, input.events);
    // Applied now rather than at the next tick: a tick boundary anywhere gives the same motion,
    // and the frame showing it can start at once.
    advance(*live);
}

void StreamServer::handle(ViewerSocket& socket, const protocol::SetShading& shading) {
    ViewStream& stream = socket.getUserData()->stream;
    stream.phong = shading.phong;
    stream.changed();
}

void StreamServer::handle(ViewerSocket& socket, const protocol::Reset&) {
    LiveRoom* live = room_of(socket);
    if (!live) return reject(socket, "not_ready", "join a room first");
    live->room.reset(socket.getUserData()->id);
}

void StreamServer::handle(ViewerSocket& socket, const protocol::SelectScene& select) {
    ViewerConnection& viewer = *socket.getUserData();
    if (viewer.room.empty()) return reject(socket, "not_ready", "join a room first");
    if (!catalog_.find(select.scene)) return reject(socket, "unknown_scene", "no scene '" + select.scene + "' in the catalog");
    if (LiveRoom* live = room_of(socket); live && live->locked && live->creator != viewer.id)
        return send(socket, protocol::error_message("room_locked", "room '" + viewer.room + "' is locked: only its creator switches scenes"));
    // Loaded already, the room switches now; else once the load is done, unless chosen otherwise meanwhile.
    if (rooms_.select_scene(viewer.room, select.scene, viewer.id))
        if (LiveRoom* live = room_of(socket)) tell_room(*live);
}

void StreamServer::handle(ViewerSocket& socket, const protocol::Place& place) {
    LiveRoom* live = room_of(socket);
    if (!live) return reject(socket, "not_ready", "join a room first");
    const glm::dvec3 eye = place.position - live->room.world().scene.anchor;
    if (!live->room.place(socket.getUserData()->id, eye, place.yaw_deg, place.pitch_deg))
        return reject(socket, "bad_message", "place: a body there would cut into a solid");
}

void StreamServer::handle(ViewerSocket& socket, const protocol::Lock& lock) {
    LiveRoom* live = room_of(socket);
    if (!live) return reject(socket, "not_ready", "join a room first");
    if (live->creator != socket.getUserData()->id)
        return send(socket, protocol::error_message("not_creator", "only the viewer who made the room locks or unlocks it"));
    live->locked = lock.locked;
    tell_room(*live);
}

void StreamServer::handle(ViewerSocket& socket, const protocol::StreamSettings& settings) {
    ViewStream& stream = socket.getUserData()->stream;
    stream.fov_deg = settings.fov_deg;
    stream.jpeg_quality = settings.jpeg_quality;
    // Each turn to auto measures the link afresh: what was measured before may be long gone.
    if (settings.auto_quality && !stream.auto_quality) stream.adaptive = AdaptiveQuality();
    stream.auto_quality = settings.auto_quality;
    stream.changed();
}

void StreamServer::handle(ViewerSocket& socket, const protocol::Ack& ack) {
    ViewStream& stream = socket.getUserData()->stream;
    if (ack.frame <= stream.last_frame_id) stream.last_acked_id = std::max(stream.last_acked_id, ack.frame);
    if (stream.auto_quality) stream.adaptive.acked(ack.frame, now());
    schedule(socket);  // a frame in flight fewer
}

}  // namespace bolyai
