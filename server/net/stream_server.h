// The WebSocket endpoint (/ws): viewers connect, say hello, join rooms and stream. It admits
// connections (Host, Origin, the room in the URL, the per-address limit), dispatches each client
// message to what it does (viewer_messages.cpp), ticks the rooms, sends news of rooms to their
// members through uWebSockets topics, and keeps every connection within bounds: messages per
// second (acks that let a frame go excepted), bytes waiting to be sent, and a deadline to join.
#pragma once

#include <chrono>
#include <string>
#include <unordered_map>

#include <App.h>
#include <nlohmann/json.hpp>

#include "net/frame_scheduler.h"
#include "net/http_service.h"
#include "net/protocol.h"
#include "net/room_registry.h"
#include "net/server_config.h"
#include "net/viewer_connection.h"

namespace bolyai {

class StreamServer {
public:
    // A connection not in a room this long after opening is closed (kCloseNotJoined): pings alone
    // must not hold a viewer's place.
    static constexpr double kJoinDeadlineSeconds = 10;
    // A socket with more than this waiting to be sent is closed: it is not reading. Frames stop
    // well before (FrameScheduler::kMaxBufferedBytes); what else may pile up (pongs, news of
    // rooms, stats) is dropped by uWebSockets beyond it.
    static constexpr unsigned kMaxBacklogBytes = 4u << 20;

    StreamServer(const ServerConfig& config, const SceneCatalog& catalog, RoomRegistry& rooms, HttpService& http,
                 AddressCounts& counts);

    // The /ws route on the app, whose loop runs the endpoint.
    void attach(uWS::App& app);
    // Every tick of the loop's timer: rooms move on, loads land, news and stats go out, and
    // connections out of bounds are closed.
    void tick();
    // Shutdown: every viewer is sent close 1001 (the app closes what is left after a grace period).
    void close_all();
    nlohmann::json health() const;

private:
    // ---- connections (stream_server.cpp) ----
    void upgrade(HttpService::Response* response, uWS::HttpRequest* request, us_socket_context_t* context);
    void open(ViewerSocket* socket);
    void closed(ViewerSocket* socket);
    void receive(ViewerSocket* socket, std::string_view text, uWS::OpCode opcode);
    bool within_rate(ViewerSocket& socket);
    void send(ViewerSocket& socket, const nlohmann::json& message);
    void reject(ViewerSocket& socket, const std::string& code, const std::string& message);
    void close_out_of_bounds();
    ViewerSocket* find(int viewer) const;

    // ---- rooms, frames, news (stream_server.cpp) ----
    double now() const;
    // Moves the room's bodies on; views that changed get frames.
    void advance(LiveRoom& live);
    void frame_done(FrameResult result);
    void schedule(ViewerSocket& socket);
    nlohmann::json room_news(const LiveRoom& live) const;
    std::string name_of(int viewer) const;  // empty if gone or unnamed
    void leave_room(int viewer, const std::string& room);
    // News of the room to its members now, or once kNewsInterval has passed since the last.
    void tell_room(LiveRoom& live);
    void send_due_news(LiveRoom& live);
    void apply_scene_news();
    void send_stats();

    // ---- what each client message does (viewer_messages.cpp) ----
    void dispatch(ViewerSocket& socket, std::variant<protocol::ClientMessage, protocol::ParseError> parsed);
    void handle(ViewerSocket& socket, const protocol::Hello& hello);
    void handle(ViewerSocket& socket, const protocol::Join& join);
    void handle(ViewerSocket& socket, const protocol::View& view);
    void handle(ViewerSocket& socket, const protocol::Input& input);
    void handle(ViewerSocket& socket, const protocol::SetShading& shading);
    void handle(ViewerSocket& socket, const protocol::Reset& reset);
    void handle(ViewerSocket& socket, const protocol::SelectScene& select);
    void handle(ViewerSocket& socket, const protocol::Ack& ack);
    void handle(ViewerSocket& socket, const protocol::StreamSettings& settings);
    void handle(ViewerSocket& socket, const protocol::Lock& lock);
    void handle(ViewerSocket& socket, const protocol::Place& place);
    void move_to_room(ViewerSocket& socket, const std::string& room);
    // The uWebSockets topic a room's members subscribe to.
    static std::string topic_of(const std::string& room);
    LiveRoom* room_of(ViewerSocket& socket);

    const ServerConfig config_;
    const std::string instance_;
    const SceneCatalog& catalog_;
    RoomRegistry& rooms_;
    HttpService& http_;
    AddressCounts& counts_;
    uWS::App* app_ = nullptr;
    uWS::Loop* loop_ = nullptr;
    const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::unordered_map<int, ViewerSocket*> viewers_;  // by id: the open connections, whose state is their own
    int next_viewer_ = 1;
    double last_stats_ = 0;
    FrameScheduler scheduler_;  // last: its threads stop first, before what their frames reach
};

}  // namespace bolyai
