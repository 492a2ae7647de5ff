#include "purkinje/hal/ros_environment.hpp"

#include "purkinje/types/error.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace purkinje::hal {
namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

[[noreturn]] void fail(const char* variable, const std::string& value, const std::string& expected) {
  throw ConfigError(std::string(variable) + "='" + value + "': expected " + expected);
}

// Host names and IPv4/IPv6 addresses only: the text goes into XML.
bool is_host(const std::string& s) {
  return !s.empty() && s.size() <= 253 && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == ':' || c == '_';
  });
}

}  // namespace

std::optional<DiscoveryRange> parse_discovery_range(const std::string& text) {
  const std::string u = upper(text);
  if (u == "SUBNET") return DiscoveryRange::kSubnet;
  if (u == "LOCALHOST") return DiscoveryRange::kLocalhost;
  if (u == "OFF") return DiscoveryRange::kOff;
  if (u == "SYSTEM_DEFAULT") return DiscoveryRange::kSystemDefault;
  return std::nullopt;
}

const char* to_string(DiscoveryRange range) {
  switch (range) {
    case DiscoveryRange::kSubnet: return "subnet";
    case DiscoveryRange::kLocalhost: return "localhost";
    case DiscoveryRange::kOff: return "off";
    case DiscoveryRange::kSystemDefault: break;
  }
  return "system_default";
}

RosEnvironment read_ros_environment(const std::function<const char*(const char*)>& getenv_fn) {
  const auto get = [&](const char* name) -> std::string {
    const char* v = getenv_fn ? getenv_fn(name) : std::getenv(name);
    return v != nullptr ? v : "";
  };
  RosEnvironment env;
  if (const std::string id = get("ROS_DOMAIN_ID"); !id.empty()) {
    char* end = nullptr;
    const unsigned long n = std::strtoul(id.c_str(), &end, 10);
    // Cyclone and rmw stop at 232: higher ids give UDP ports past 65535.
    if (!std::isdigit(static_cast<unsigned char>(id.front())) || *end != '\0' || n > 232)
      fail("ROS_DOMAIN_ID", id, "an integer 0..232");
    env.domain_id = static_cast<std::uint32_t>(n);
  }
  if (const std::string range = get("ROS_AUTOMATIC_DISCOVERY_RANGE"); !range.empty()) {
    const std::optional<DiscoveryRange> r = parse_discovery_range(range);
    if (!r) fail("ROS_AUTOMATIC_DISCOVERY_RANGE", range, "SUBNET, LOCALHOST, OFF or SYSTEM_DEFAULT");
    env.range = *r;
  } else if (const std::string local = get("ROS_LOCALHOST_ONLY"); !local.empty()) {
    if (local != "0" && local != "1") fail("ROS_LOCALHOST_ONLY", local, "0 or 1");
    if (local == "1") env.range = DiscoveryRange::kLocalhost;
  }
  const std::string peers = get("ROS_STATIC_PEERS");
  for (std::size_t from = 0; from <= peers.size();) {
    const std::size_t to = std::min(peers.find(';', from), peers.size());
    const std::string peer = peers.substr(from, to - from);
    if (!peer.empty()) {
      if (!is_host(peer)) fail("ROS_STATIC_PEERS", peers, "host names or addresses separated by ';'");
      env.static_peers.push_back(peer);
    }
    from = to + 1;
  }
  return env;
}

std::string cyclone_discovery_fragment(DiscoveryRange range, const std::vector<std::string>& static_peers) {
  std::vector<std::string> peers = static_peers;
  std::string general;
  if (range == DiscoveryRange::kLocalhost) {
    general = "<Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>";
    peers.insert(peers.begin(), "127.0.0.1");
  } else if (range == DiscoveryRange::kOff) {
    general = "<Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces><AllowMulticast>false</AllowMulticast>";
  }
  if (general.empty() && peers.empty()) return "";
  std::string discovery;
  if (!peers.empty()) {
    // Unicast discovery needs well-known ports: a participant index per process.
    discovery = "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>32</MaxAutoParticipantIndex><Peers>";
    for (const std::string& p : peers) {
      if (!is_host(p)) throw ConfigError("static peer '" + p + "': expected a host name or an address");
      discovery += "<Peer address=\"" + p + "\"/>";
    }
    discovery += "</Peers></Discovery>";
  }
  return "<CycloneDDS><Domain id=\"any\">" + (general.empty() ? "" : "<General>" + general + "</General>") + discovery +
         "</Domain></CycloneDDS>";
}

}  // namespace purkinje::hal
