#pragma once
// A non-blocking IPv4 UDP socket (RAII) and "udp://HOST:PORT" parsing.

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace marmot::executor {

struct UdpEndpoint {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;
  std::string text() const { return host + ":" + std::to_string(port); }
};

/// Parses "udp://HOST:PORT" or "HOST:PORT" (HOST a dotted IPv4 address); throws
/// std::invalid_argument saying what is wrong.
UdpEndpoint parseUdpEndpoint(const std::string& text);
/// True for 127.0.0.0/8.
bool isLoopback(const std::string& host);

class UdpSocket {
 public:
  /// Binds to host:port (port 0: any free port). Throws std::runtime_error with errno text.
  UdpSocket(const std::string& host, std::uint16_t port);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  std::uint16_t localPort() const { return local_port_; }
  /// Sends to `to`; false (and errno text in lastError()) if the send failed.
  bool sendTo(std::span<const std::uint8_t> bytes, const UdpEndpoint& to);
  /// One datagram if one is waiting (non-blocking), with its sender; nullopt otherwise.
  /// Returns the size received (datagrams larger than the buffer are truncated and flagged by
  /// returning buffer.size() + 1). `arrival_ns`: when the kernel queued the datagram on this socket
  /// (SO_TIMESTAMPNS), on the CLOCK_MONOTONIC scale of monotonicNowNs(); not when it was read.
  std::optional<std::size_t> receive(std::span<std::uint8_t> buffer, UdpEndpoint* from = nullptr,
                                     std::int64_t* arrival_ns = nullptr);
  /// Waits up to timeout_s for a datagram to be readable.
  bool waitReadable(double timeout_s);
  const std::string& lastError() const { return last_error_; }

 private:
  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  std::string last_error_;
};

}  // namespace marmot::executor
