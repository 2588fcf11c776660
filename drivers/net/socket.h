#pragma once

#include <netinet/in.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"

namespace legd::net {

// Owns a file descriptor; closes it once.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  UniqueFd(UniqueFd&& o) noexcept : fd_(o.release()) {}
  UniqueFd& operator=(UniqueFd&& o) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd() { reset(); }

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release();
  void reset(int fd = -1);

 private:
  int fd_ = -1;
};

// An IPv4 socket address from a numeric host or a name ("localhost").
absl::StatusOr<sockaddr_in> ResolveIpv4(const std::string& host, uint16_t port);
std::string FormatIpv4(const sockaddr_in& addr);  // "1.2.3.4:port"

// A listening TCP socket on host:port (0: any free port), non-blocking.
absl::StatusOr<UniqueFd> ListenTcp(const std::string& host, uint16_t port, int backlog = 4);
// A connected TCP socket within `timeout`, blocking afterwards, TCP_NODELAY.
absl::StatusOr<UniqueFd> ConnectTcp(const std::string& host, uint16_t port, absl::Duration timeout);
// Sends small writes at once (TCP_NODELAY): a sensor's packets must not wait
// for the ACK of the ones before.
void NoDelay(int fd);
// Acknowledges what this socket receives at once, until its next read
// (TCP_QUICKACK, which Linux clears as it goes: set it after every read).
// A sender that holds small segments back for an ACK (Nagle) would
// otherwise wait out the receiver's delayed ACK - up to 40 ms a scan.
void QuickAck(int fd);
// A UDP socket bound to host:port (0: any free port).
absl::StatusOr<UniqueFd> BindUdp(const std::string& host, uint16_t port);
// Connects a bound UDP socket to `peer`'s address with port 0, so that the
// kernel delivers only datagrams from that address, from any source port
// (a device need not say which port it sends from). Datagrams queued
// before the call stay queued: a reader that must not take them compares
// each sender too. Returns the peer's address.
absl::StatusOr<sockaddr_in> ConnectUdp(int fd, const std::string& peer);

// The local port of a bound socket.
absl::StatusOr<uint16_t> LocalPort(int fd);
// The local IPv4 address this host uses to reach `host`, for telling a
// device where to send UDP (connect() on a UDP socket sends nothing).
absl::StatusOr<std::string> LocalAddressTowards(const std::string& host);

// Runs `stop` (which stops a civetweb server listening on host:port) while
// connecting to that port now and then: civetweb's listener polls in 2 s
// quanta and a connection wakes it, so the stop takes milliseconds.
void StopWakingListener(const std::string& host, uint16_t port, const std::function<void()>& stop);

// Asks the kernel to stamp what `fd` receives (SO_TIMESTAMPNS), for
// ReceiveStamped: TCP and UDP sockets; others may ignore it. False when the
// kernel refuses; readers then date reads by their own bounds.
bool StampReceives(int fd);

// One read with the kernel's stamp of it.
struct Received {
  ssize_t bytes = 0;
  int error = 0;  // errno when bytes < 0
  // When the host received the newest bytes read (CLOCK_REALTIME), where
  // the kernel stamped them (StampReceives).
  std::optional<absl::Time> kernel_stamp;
};
// One recvmsg of up to `len` bytes into `buf`; the sender's address into
// `*from` when given (UDP).
Received ReceiveStamped(int fd, void* buf, size_t len, sockaddr_in* from = nullptr);

// Waits until `fd` is readable: true, false on timeout, or an error.
absl::StatusOr<bool> WaitReadable(int fd, absl::Duration timeout);

}  // namespace legd::net
