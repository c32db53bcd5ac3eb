#include "udp_link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace mavoid::apps {

std::optional<UdpEndpoint> parse_udp_endpoint(const std::string& text, std::string& error) {
  error.clear();
  UdpEndpoint e;
  std::string rest;
  if (text.rfind("udpout:", 0) == 0) {
    rest = text.substr(7);
  } else if (text.rfind("udpin:", 0) == 0) {
    e.listen = true;
    rest = text.substr(6);
  } else {
    error = "'" + text + "' is not udpout:HOST:PORT or udpin:HOST:PORT";
    return std::nullopt;
  }
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos) {
    error = "'" + text + "' has no :PORT";
    return std::nullopt;
  }
  const std::string host = rest.substr(0, colon), port = rest.substr(colon + 1);
  if (!host.empty()) e.host = host;
  in_addr addr{};
  if (::inet_pton(AF_INET, e.host.c_str(), &addr) != 1) {
    error = "'" + e.host + "' in '" + text + "' is not an IPv4 address (such as 127.0.0.1)";
    return std::nullopt;
  }
  if (e.host == "0.0.0.0" && !e.listen) {
    error = "udpout needs the address to send to, not 0.0.0.0";
    return std::nullopt;
  }
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || p < 1 || p > 65535) {
    error = "port '" + port + "' in '" + text + "' is not in [1, 65535]";
    return std::nullopt;
  }
  e.port = static_cast<std::uint16_t>(p);
  return e;
}

UdpLink::UdpLink(const UdpEndpoint& endpoint) : listen_(endpoint.listen) {
  const std::string name = std::string(endpoint.listen ? "udpin:" : "udpout:") + endpoint.host + ":" +
                           std::to_string(endpoint.port);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(name + ": cannot make a UDP socket: " + std::strerror(errno));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(endpoint.port);
  ::inet_pton(AF_INET, endpoint.host.c_str(), &addr.sin_addr);
  if (endpoint.listen) {
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      throw std::runtime_error(name + ": cannot listen there: " + why);
    }
  } else {
    peer_ = addr;
    peer_known_ = true;
  }
}

UdpLink::~UdpLink() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t UdpLink::receive(const std::function<void(std::span<const std::uint8_t>)>& on_datagram,
                             std::size_t max_datagrams) {
  std::array<std::uint8_t, 65536> buffer;
  std::size_t count = 0;
  while (count < max_datagrams) {
    sockaddr_in from{};
    socklen_t from_len = sizeof from;
    const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), 0, reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n < 0) {
      if (errno == EINTR) continue;
      break;  // EAGAIN: nothing more; anything else (ECONNREFUSED after a send to nobody): try later
    }
    if (listen_) {
      peer_ = from;
      peer_known_ = true;
    }
    ++count;
    on_datagram(std::span<const std::uint8_t>(buffer.data(), static_cast<std::size_t>(n)));
  }
  return count;
}

bool UdpLink::send(std::span<const std::uint8_t> datagram) {
  if (!peer_known_) return false;
  const ssize_t n = ::sendto(fd_, datagram.data(), datagram.size(), MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
  if (n != static_cast<ssize_t>(datagram.size())) {
    ++send_errors_;
    return false;
  }
  return true;
}

}  // namespace mavoid::apps
