// Who may be served: the names the server answers to (Host), who may open a WebSocket (the Origin
// allow-list), the client's address (seen through a trusted proxy), and how many connections one
// address holds. No sockets here.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace bolyai {

// An upgrade's Origin header against the allow-list. Browsers always send Origin on a WebSocket
// upgrade, so a request without one is not from a web page and cannot be a cross-site attack: it
// is allowed (the per-address limit still holds). With an empty list, the page must come from the
// host the request was sent to (Origin's host[:port] equals the Host header) or from localhost,
// 127.0.0.1 or [::1] on any port. Otherwise Origin must equal an entry ("https://host[:port]",
// compared without case), or an entry is "*".
bool origin_allowed(std::string_view origin, std::string_view host, const std::vector<std::string>& allowed);

// Whether a request's Host header names this server. Against DNS rebinding: a page of evil.example
// whose name was made to resolve to this machine would otherwise be served, and be its own origin.
// Allowed: no Host (HTTP/1.0; not a browser), an IP address, localhost and names under
// .localhost, the machine's own name, and the allow-list's entries: a name (compared without
// case), ".name" for it and every name under it, or "*" for any.
bool host_allowed(std::string_view host, const std::vector<std::string>& allowed, std::string_view own_name);

// The text form (inet_ntop) of a binary IPv4 or IPv6 address as the socket layer reports it;
// IPv4-mapped IPv6 addresses become plain IPv4. Empty for anything else.
std::string address_text(std::string_view binary);

// The same address in canonical text ("::1", "127.0.0.1"); empty when it is not an address.
std::string canonical_address(std::string_view text);

// Whom a connection is from: the peer, unless the peer is a trusted proxy, in which case the
// address that proxy reports (X-Real-IP, else the last X-Forwarded-For entry, the one the proxy
// appended). A proxy's report that is not an address is ignored.
std::string client_address(const std::string& peer, std::string_view real_ip, std::string_view forwarded_for,
                           const std::vector<std::string>& trusted_proxies);

// Open connections per client address.
class AddressCounts {
public:
    int count(const std::string& address) const;
    void add(const std::string& address) { ++counts_[address]; }
    void remove(const std::string& address);

private:
    std::map<std::string, int, std::less<>> counts_;
};

}  // namespace bolyai
