// Plain HTTP on the server's port: the built client (GET and HEAD), /healthz, and the answers that
// refuse a request. Every answer names the instance (X-Bolyai-Instance), uWebSockets' own to
// requests it cannot parse (400, 431, 505) too. Only hosts the server answers to are served
// (net/admission.h). Every connection counts toward its address's limit, plain HTTP and WebSockets
// alike; idle keep-alive connections make way for new ones of their address. A body that does not
// fit the socket at once goes out as the client reads it, and a client that pipelines another
// request meanwhile is cut off (uWebSockets does): an unread socket holds one answer at most.
#pragma once

#include <array>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <App.h>
#include <nlohmann/json.hpp>

#include "net/admission.h"
#include "net/static_files.h"

namespace bolyai {

struct HttpConfig {
    std::string instance;
    std::vector<std::string> allowed_hosts;    // beyond localhost and addresses (net/admission.h)
    std::vector<std::string> trusted_proxies;  // whose connections count for the clients they carry, not their own
    int max_connections_per_address = 8;
};

class HttpService {
public:
    using Response = uWS::HttpResponse<false>;

    // health: the body of /healthz. counts: shared with the WebSocket endpoint.
    HttpService(HttpConfig config, const StaticFiles& files, AddressCounts& counts, std::function<nlohmann::json()> health);
    // Routes and connection accounting on the app; the parser's error answers, process-wide.
    void attach(uWS::App& app);

    // Whether the request names a host this server answers to; if not, it is answered 403.
    bool host_admitted(Response* response, uWS::HttpRequest* request);
    // For an upgrade: whether the connection may become a WebSocket of the client at `address`
    // (if not, it is answered 429). If so it counts for that address from now on, until the
    // WebSocket's close gives its place back.
    bool hand_over(Response* response, const std::string& address);
    // A plain-text answer (for HEAD without its body); close: end the connection after it.
    void answer(Response* response, std::string_view status, std::string_view text, bool head = false, bool close = false);
    // Closes every plain HTTP connection (shutdown).
    void close_all();

private:
    struct Connection {
        std::string address;  // empty: not counted (a trusted proxy's)
        std::chrono::steady_clock::time_point last_request;
        bool busy = false;  // an answer is still going out
    };
    void opened(Response* response);
    void closed(Response* response);
    // Within its address's limit, making way by closing that address's oldest idle connection.
    bool within_limit(Response* response);
    bool close_idle(const std::string& address, const Response* keep);
    void serve_file(Response* response, uWS::HttpRequest* request, bool head);
    void serve_health(Response* response, uWS::HttpRequest* request, bool head);
    // The body paced by the client's reading; headers written already.
    void send_body(Response* response, std::shared_ptr<const std::string> body, bool head);
    void set_busy(const Response* response, bool busy);
    void set_error_answers();

    HttpConfig config_;
    const StaticFiles& files_;
    AddressCounts& counts_;
    std::function<nlohmann::json()> health_;
    std::string own_name_;  // the machine's
    std::unordered_map<const Response*, Connection> connections_;
    std::array<std::string, 4> error_answers_;  // by uWebSockets' HttpError
};

}  // namespace bolyai
