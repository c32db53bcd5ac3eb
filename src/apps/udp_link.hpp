#pragma once
// MAVLink over UDP at the edge, endpoints spelled as MAVProxy and QGroundControl's users know
// them: udpout:HOST:PORT sends to HOST:PORT (a ground station listening there, QGroundControl's
// 14550) and reads what comes back; udpin:HOST:PORT listens on HOST:PORT and answers whoever
// sent last. Non-blocking, no threads; HOST must be an IPv4 address (127.0.0.1 by default:
// loopback unless the user names another).
#include <netinet/in.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

namespace mavoid::apps {

struct UdpEndpoint {
  bool listen = false;  // udpin
  std::string host = "127.0.0.1";
  std::uint16_t port = 14550;
};

// Parses "udpout:HOST:PORT", "udpin:HOST:PORT" (or udpin::PORT for loopback); empty error
// when it parses, else why not.
std::optional<UdpEndpoint> parse_udp_endpoint(const std::string& text, std::string& error);

class UdpLink {
 public:
  // Throws std::runtime_error naming the endpoint when the socket cannot be made or bound.
  explicit UdpLink(const UdpEndpoint& endpoint);
  ~UdpLink();
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;
  // The datagrams waiting, each handed over whole, at most max_datagrams of them (a flood
  // waits for the next call, so that the caller's loop goes on); returns how many.
  std::size_t receive(const std::function<void(std::span<const std::uint8_t>)>& on_datagram,
                      std::size_t max_datagrams = 64);
  // One datagram to the peer; false when there is none yet (udpin before anyone spoke) or the
  // kernel refused it (a full buffer, a peer that went away): UDP drops, the link goes on.
  bool send(std::span<const std::uint8_t> datagram);
  [[nodiscard]] bool has_peer() const { return peer_known_; }
  [[nodiscard]] std::uint64_t send_errors() const { return send_errors_; }

 private:
  int fd_ = -1;
  sockaddr_in peer_{};
  bool peer_known_ = false;
  bool listen_ = false;
  std::uint64_t send_errors_ = 0;
};

}  // namespace mavoid::apps
