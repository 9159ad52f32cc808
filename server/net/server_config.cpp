#include "net/server_config.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstring>

namespace bolyai {

std::string instance_id_of(const ServerConfig& config) {
    if (!config.instance_id.empty()) return config.instance_id;
    char host[256] = {};
    if (gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "bolyai");
    std::string id = std::string(host) + ":" + std::to_string(config.port);
    for (char& c : id)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-' && c != ':') c = '-';
    return id;
}

int tick_interval_ms(const ServerConfig& config) { return std::max(1, int(1000.0 / config.tick_hz + 0.5)); }

}  // namespace bolyai
