#include "marmot/executor/udp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "marmot/executor/loop_clock.hpp"

namespace marmot::executor {
namespace {

sockaddr_in toAddress(const UdpEndpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.port);
  if (inet_pton(AF_INET, e.host.c_str(), &a.sin_addr) != 1)
    throw std::invalid_argument("'" + e.host + "' is not an IPv4 address");
  return a;
}

std::int64_t toNs(const timespec& ts) { return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec; }

/// The kernel's receive time of a datagram (SO_TIMESTAMPNS: CLOCK_REALTIME) moved onto
/// CLOCK_MONOTONIC by the present offset between the two clocks. Without a timestamp, or if the
/// wall clock jumped so that it would lie in the future: now.
std::int64_t arrivalOnMonotonicClock(msghdr& msg) {
  const std::int64_t mono_now = monotonicNowNs();
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS) continue;
    timespec received{}, wall_now{};
    std::memcpy(&received, CMSG_DATA(c), sizeof received);
    clock_gettime(CLOCK_REALTIME, &wall_now);
    const std::int64_t age = toNs(wall_now) - toNs(received);
    return age > 0 ? mono_now - age : mono_now;
  }
  return mono_now;
}

}  // namespace

UdpEndpoint parseUdpEndpoint(const std::string& text) {
  std::string rest = text;
  if (rest.rfind("udp://", 0) == 0) rest = rest.substr(6);
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == rest.size())
    throw std::invalid_argument("'" + text + "' is not udp://HOST:PORT");
  UdpEndpoint e;
  e.host = rest.substr(0, colon);
  const std::string port = rest.substr(colon + 1);
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (*end != '\0' || p < 1 || p > 65535) throw std::invalid_argument("'" + port + "' is not a port number (1-65535)");
  e.port = static_cast<std::uint16_t>(p);
  in_addr a{};
  if (inet_pton(AF_INET, e.host.c_str(), &a) != 1)
    throw std::invalid_argument("'" + e.host + "' is not an IPv4 address (e.g. 127.0.0.1)");
  return e;
}

bool isLoopback(const std::string& host) {
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 24) == 127;
}

UdpSocket::UdpSocket(const std::string& host, std::uint16_t port) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("cannot open a UDP socket: ") + std::strerror(errno));
  const sockaddr_in a = toAddress({host, port});
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error("cannot bind UDP " + host + ":" + std::to_string(port) + ": " + std::strerror(err));
  }
  const int on = 1;  // kernel receive timestamps (see receive())
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error(std::string("cannot enable UDP receive timestamps: ") + std::strerror(err));
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  local_port_ = ntohs(bound.sin_port);
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSocket::sendTo(std::span<const std::uint8_t> bytes, const UdpEndpoint& to) {
  const sockaddr_in a = toAddress(to);
  const ssize_t sent = ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  if (sent == static_cast<ssize_t>(bytes.size())) return true;
  last_error_ = sent < 0 ? std::strerror(errno) : "short send";
  return false;
}

std::optional<std::size_t> UdpSocket::receive(std::span<std::uint8_t> buffer, UdpEndpoint* from,
                                              std::int64_t* arrival_ns) {
  for (;;) {
    sockaddr_in a{};
    iovec io{buffer.data(), buffer.size()};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
    msghdr msg{};
    msg.msg_name = &a;
    msg.msg_namelen = sizeof a;
    msg.msg_iov = &io;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t got = ::recvmsg(fd_, &msg, MSG_TRUNC);
    if (got < 0) {
      if (errno == EINTR) continue;
      // ECONNREFUSED: an ICMP "port unreachable" from an earlier send; nothing to read.
      if (errno != EAGAIN && errno != EWOULDBLOCK) last_error_ = std::strerror(errno);
      if (errno == ECONNREFUSED) continue;
      return std::nullopt;
    }
    if (from) {
      char host[INET_ADDRSTRLEN] = "";
      inet_ntop(AF_INET, &a.sin_addr, host, sizeof host);
      from->host = host;
      from->port = ntohs(a.sin_port);
    }
    if (arrival_ns) *arrival_ns = arrivalOnMonotonicClock(msg);
    const auto size = static_cast<std::size_t>(got);
    return size > buffer.size() ? buffer.size() + 1 : size;
  }
}

bool UdpSocket::waitReadable(double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, static_cast<int>(timeout_s * 1e3)) > 0;
}

}  // namespace marmot::executor
