#include "net/http_service.h"

#include <unistd.h>

#include <algorithm>

namespace bolyai {
namespace {

using Clock = std::chrono::steady_clock;

std::string machine_name() {
    char name[256] = {};
    return gethostname(name, sizeof name - 1) == 0 ? name : "";
}

bool is_trusted(const std::string& address, const std::vector<std::string>& proxies) {
    return std::any_of(proxies.begin(), proxies.end(), [&](const std::string& proxy) { return canonical_address(proxy) == address; });
}

}  // namespace

HttpService::HttpService(HttpConfig config, const StaticFiles& files, AddressCounts& counts,
                         std::function<nlohmann::json()> health)
    : config_(std::move(config)), files_(files), counts_(counts), health_(std::move(health)), own_name_(machine_name()) {}

void HttpService::attach(uWS::App& app) {
    set_error_answers();
    app.filter([this](Response* response, int event) { event > 0 ? opened(response) : closed(response); });
    app.get("/healthz", [this](Response* response, uWS::HttpRequest* request) { serve_health(response, request, false); });
    app.head("/healthz", [this](Response* response, uWS::HttpRequest* request) { serve_health(response, request, true); });
    app.get("/*", [this](Response* response, uWS::HttpRequest* request) { serve_file(response, request, false); });
    app.head("/*", [this](Response* response, uWS::HttpRequest* request) { serve_file(response, request, true); });
    app.any("/*", [this](Response* response, uWS::HttpRequest*) {
        // The status first, then Allow, which a 405 must carry; answer() adds the rest.
        response->writeStatus("405 Method Not Allowed")->writeHeader("Allow", "GET, HEAD");
        answer(response, "405 Method Not Allowed", "only GET and HEAD are served here\n", false, true);
    });
}

void HttpService::set_error_answers() {
    const std::pair<int, std::string> errors[] = {
        {uWS::HTTP_ERROR_505_HTTP_VERSION_NOT_SUPPORTED, "505 HTTP Version Not Supported|this server speaks HTTP/1.1 and HTTP/1.0\n"},
        {uWS::HTTP_ERROR_431_REQUEST_HEADER_FIELDS_TOO_LARGE, "431 Request Header Fields Too Large|the request's headers are too large\n"},
        {uWS::HTTP_ERROR_400_BAD_REQUEST, "400 Bad Request|a malformed request (HTTP/1.1 needs a Host header)\n"},
    };
    for (const auto& [error, text] : errors) {
        std::string status = text.substr(0, text.find('|')), body = text.substr(text.find('|') + 1);
        error_answers_[error] = "HTTP/1.1 " + status + "\r\nConnection: close\r\nX-Bolyai-Instance: " + config_.instance +
                                "\r\nContent-Type: text/plain\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n" +
                                body;
        uWS::httpErrorResponses[error] = error_answers_[error];
    }
}

void HttpService::opened(Response* response) {
    std::string address = address_text(response->getRemoteAddress());
    // A proxy's connections carry many clients; its X-Real-IP names each at the upgrade.
    if (is_trusted(address, config_.trusted_proxies)) address.clear();
    if (!address.empty()) counts_.add(address);
    connections_[response] = {std::move(address), Clock::now(), false};
}

void HttpService::closed(Response* response) {
    auto found = connections_.find(response);
    if (found == connections_.end()) return;
    if (!found->second.address.empty()) counts_.remove(found->second.address);
    connections_.erase(found);
}

bool HttpService::close_idle(const std::string& address, const Response* keep) {
    auto oldest = connections_.end();
    for (auto it = connections_.begin(); it != connections_.end(); ++it)
        if (it->first != keep && !it->second.busy && it->second.address == address &&
            (oldest == connections_.end() || it->second.last_request < oldest->second.last_request))
            oldest = it;
    if (oldest == connections_.end()) return false;
    us_socket_close(0, reinterpret_cast<us_socket_t*>(const_cast<Response*>(oldest->first)), 0, nullptr);  // counted out by closed()
    return true;
}

bool HttpService::within_limit(Response* response) {
    auto found = connections_.find(response);
    if (found == connections_.end() || found->second.address.empty()) return true;
    found->second.last_request = Clock::now();
    const std::string address = found->second.address;
    while (counts_.count(address) > config_.max_connections_per_address)
        if (!close_idle(address, response)) {
            answer(response, "429 Too Many Requests",
                   address + " already has " + std::to_string(config_.max_connections_per_address) +
                       " connections open, the most one address may have (--max-connections-per-address)\n",
                   false, true);
            return false;
        }
    return true;
}

bool HttpService::hand_over(Response* response, const std::string& address) {
    auto found = connections_.find(response);
    const bool counted_here = found != connections_.end() && found->second.address == address;
    int others = counts_.count(address) - (counted_here ? 1 : 0);
    while (others >= config_.max_connections_per_address && close_idle(address, response)) --others;
    if (others >= config_.max_connections_per_address) {
        answer(response, "429 Too Many Requests",
               address + " already has " + std::to_string(config_.max_connections_per_address) +
                   " connections open, the most one address may have (--max-connections-per-address)\n",
               false, true);
        return false;
    }
    if (found != connections_.end()) {
        if (!found->second.address.empty()) counts_.remove(found->second.address);
        connections_.erase(found);  // a WebSocket from now on: uWebSockets moves it out of HTTP's hands
    }
    counts_.add(address);
    return true;
}

bool HttpService::host_admitted(Response* response, uWS::HttpRequest* request) {
    std::string_view host = request->getHeader("host");
    if (host_allowed(host, config_.allowed_hosts, own_name_)) return true;
    answer(response, "403 Forbidden",
           "host '" + std::string(host.substr(0, 255)) +
               "' is not one this server answers to (localhost, its addresses and --allowed-hosts)\n",
           request->getMethod() == "head");
    return false;
}

void HttpService::answer(Response* response, std::string_view status, std::string_view text, bool head, bool close) {
    response->writeStatus(status)->writeHeader("X-Bolyai-Instance", config_.instance)->writeHeader("Content-Type", "text/plain");
    if (close) response->writeHeader("Connection", "close");
    if (head) {
        response->writeHeader("Content-Length", std::uint64_t(text.size()))->endWithoutBody(std::nullopt, close);
        return;
    }
    response->end(text, close);
}

void HttpService::serve_file(Response* response, uWS::HttpRequest* request, bool head) {
    if (!host_admitted(response, request) || !within_limit(response)) return;
    auto file = files_.get(request->getUrl());
    if (!file) return answer(response, "404 Not Found", "not found\n", head);
    response->writeStatus("200 OK")
        ->writeHeader("X-Bolyai-Instance", config_.instance)
        ->writeHeader("Content-Type", file->content_type)
        ->writeHeader("X-Content-Type-Options", "nosniff")
        ->writeHeader("Cache-Control", "no-cache");
    send_body(response, std::make_shared<const std::string>(std::move(file->content)), head);
}

// For load balancers and container health checks: answers while the event loop runs.
void HttpService::serve_health(Response* response, uWS::HttpRequest* request, bool head) {
    if (!host_admitted(response, request) || !within_limit(response)) return;
    response->writeStatus("200 OK")
        ->writeHeader("X-Bolyai-Instance", config_.instance)
        ->writeHeader("Content-Type", "application/json")
        ->writeHeader("Cache-Control", "no-store");
    send_body(response, std::make_shared<const std::string>(health_().dump() + "\n"), head);
}

void HttpService::send_body(Response* response, std::shared_ptr<const std::string> body, bool head) {
    if (head) {
        response->writeHeader("Content-Length", std::uint64_t(body->size()))->endWithoutBody();
        return;
    }
    if (response->tryEnd(*body, body->size()).second) return;
    set_busy(response, true);
    // The rest as the client reads: the answer's bytes stay here, in one shared copy, not in the
    // socket's buffer.
    response->onWritable([this, response, body](std::uintmax_t offset) {
        auto [ok, done] = response->tryEnd(std::string_view(*body).substr(offset), body->size());
        if (done) set_busy(response, false);
        return ok;
    });
    response->onAborted([] {});  // closed half-way: closed() has counted it out
}

void HttpService::set_busy(const Response* response, bool busy) {
    if (auto found = connections_.find(response); found != connections_.end()) found->second.busy = busy;
}

void HttpService::close_all() {
    std::vector<const Response*> open;
    for (const auto& [response, connection] : connections_) open.push_back(response);
    for (const Response* response : open)
        us_socket_close(0, reinterpret_cast<us_socket_t*>(const_cast<Response*>(response)), 0, nullptr);
}

}  // namespace bolyai
