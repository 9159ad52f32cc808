#include "net/admission.h"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <optional>

namespace bolyai {
namespace {

std::string lower(std::string_view text) {
    std::string out(text);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return out;
}

std::string_view trim(std::string_view text) {
    while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
    return text;
}

// "localhost:5173" -> "localhost", "[::1]:8080" -> "[::1]".
std::string_view host_of(std::string_view authority) {
    if (!authority.empty() && authority.front() == '[') return authority.substr(0, authority.find(']') + 1);
    return authority.substr(0, authority.find(':'));
}

bool is_address(std::string_view name) {
    if (name.size() > 2 && name.front() == '[' && name.back() == ']') name = name.substr(1, name.size() - 2);
    std::string copy(name);
    unsigned char binary[16];
    return inet_pton(AF_INET, copy.c_str(), binary) == 1 || inet_pton(AF_INET6, copy.c_str(), binary) == 1;
}

bool ends_with(std::string_view text, std::string_view end) {
    return text.size() >= end.size() && text.substr(text.size() - end.size()) == end;
}

// The name in a Host header ("name", "name:port", "[v6]:port"); nothing if anything else follows it.
std::optional<std::string> host_name(std::string_view host) {
    std::string authority = lower(trim(host));
    std::string name(host_of(authority));
    std::string_view rest = std::string_view(authority).substr(name.size());
    if (!rest.empty() && (rest.size() < 2 || rest.size() > 6 || rest[0] != ':' ||
                          !std::all_of(rest.begin() + 1, rest.end(), [](unsigned char c) { return std::isdigit(c); })))
        return std::nullopt;
    if (!name.empty() && name.back() == '.') name.pop_back();  // "localhost." is localhost
    return name;
}

}  // namespace

bool host_allowed(std::string_view host, const std::vector<std::string>& allowed, std::string_view own_name) {
    std::optional<std::string> parsed = host_name(host);
    if (!parsed) return false;
    const std::string& name = *parsed;
    if (name.empty() || is_address(name) || name == "localhost" || ends_with(name, ".localhost")) return true;
    if (name == lower(own_name)) return true;
    return std::any_of(allowed.begin(), allowed.end(), [&](const std::string& entry) {
        std::string wanted = lower(entry);
        if (wanted == "*" || wanted == name) return true;
        return wanted.size() > 1 && wanted.front() == '.' && (ends_with(name, wanted) || name == wanted.substr(1));
    });
}

bool origin_allowed(std::string_view origin, std::string_view host, const std::vector<std::string>& allowed) {
    if (origin.empty()) return true;
    std::string wanted = lower(origin);
    if (!allowed.empty())
        return std::any_of(allowed.begin(), allowed.end(), [&](const std::string& entry) {
            return entry == "*" || lower(entry) == wanted;
        });
    auto scheme_end = wanted.find("://");
    if (scheme_end == std::string::npos) return false;  // "null" (sandboxed pages, file://) and the like
    std::string_view scheme = std::string_view(wanted).substr(0, scheme_end);
    if (scheme != "http" && scheme != "https") return false;
    std::string_view authority = std::string_view(wanted).substr(scheme_end + 3);
    if (authority.empty() || authority.find('/') != std::string_view::npos) return false;
    if (authority == lower(host)) return true;
    std::string_view name = host_of(authority);
    return name == "localhost" || name == "127.0.0.1" || name == "[::1]";
}

std::string address_text(std::string_view binary) {
    char text[INET6_ADDRSTRLEN] = {};
    if (binary.size() == 4) return inet_ntop(AF_INET, binary.data(), text, sizeof text) ? text : "";
    if (binary.size() != 16) return "";
    static const unsigned char kMappedPrefix[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xff, 0xff};
    if (std::memcmp(binary.data(), kMappedPrefix, 12) == 0) return address_text(binary.substr(12));
    return inet_ntop(AF_INET6, binary.data(), text, sizeof text) ? text : "";
}

std::string canonical_address(std::string_view text) {
    std::string copy(trim(text));
    unsigned char binary[16];
    if (inet_pton(AF_INET, copy.c_str(), binary) == 1) return address_text(std::string_view(reinterpret_cast<char*>(binary), 4));
    if (inet_pton(AF_INET6, copy.c_str(), binary) == 1) return address_text(std::string_view(reinterpret_cast<char*>(binary), 16));
    return "";
}

std::string client_address(const std::string& peer, std::string_view real_ip, std::string_view forwarded_for,
                           const std::vector<std::string>& trusted_proxies) {
    bool trusted = std::any_of(trusted_proxies.begin(), trusted_proxies.end(),
                               [&](const std::string& proxy) { return canonical_address(proxy) == peer; });
    if (!trusted) return peer;
    if (std::string reported = canonical_address(real_ip); !reported.empty()) return reported;
    auto last_comma = forwarded_for.rfind(',');
    std::string_view last = last_comma == std::string_view::npos ? forwarded_for : forwarded_for.substr(last_comma + 1);
    if (std::string reported = canonical_address(last); !reported.empty()) return reported;
    return peer;
}

int AddressCounts::count(const std::string& address) const {
    auto found = counts_.find(address);
    return found == counts_.end() ? 0 : found->second;
}

void AddressCounts::remove(const std::string& address) {
    auto found = counts_.find(address);
    if (found == counts_.end()) return;
    if (--found->second <= 0) counts_.erase(found);
}

}  // namespace bolyai
