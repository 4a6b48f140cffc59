// Who may use `flexmbd serve`, and how much at once (docs/server.md, "Access"): the access
// token that a bind beyond loopback requires (REST under /api/ and the WebSocket upgrade),
// and the count of REST requests in flight per client address.
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace flexmbd::server {

// True for 127.0.0.0/8, ::1, ::ffff:127.x.y.z and "localhost"; false for anything else
// (a host name, a wildcard such as 0.0.0.0, a LAN address).
bool isLoopback(const std::string& address);

// 32 hex characters (128 bits) from /dev/urandom. Throws std::runtime_error when it cannot
// be read.
std::string generateToken();

// given == expected, in a time that depends on the lengths only (not on where they differ).
bool sameToken(const std::string& given, const std::string& expected);

// The token of an `Authorization: Bearer T` header value; "" when it is not one.
std::string bearerToken(const std::string& authorization);

// The page's address with its token: http://HOST:PORT/?token=T ([HOST] for IPv6; the
// machine's host name for a wildcard bind).
std::string pageUrl(const std::string& bind, int port, const std::string& token);

// The largest --max-requests-per-client: half of the REST server's 32 threads, so that one
// client never holds all of them.
constexpr std::size_t kMaxRequestsPerClientLimit = 16;

// Requests in flight per client address, at most `limit` each. Thread-safe.
class ClientLimiter {
 public:
  explicit ClientLimiter(std::size_t limit) : limit_(limit) {}
  // Counts one more request of `client`; false (nothing counted) when it has `limit` already.
  bool acquire(const std::string& client);
  void release(const std::string& client);
  std::size_t inFlight(const std::string& client) const;
  // Addresses with a request in flight (entries at zero are removed).
  std::size_t clients() const;
  std::size_t limit() const { return limit_; }

 private:
  const std::size_t limit_;
  mutable std::mutex m_;
  std::unordered_map<std::string, std::size_t> in_flight_;
};

// One counted request: released when destroyed.
class ClientSlot {
 public:
  ClientSlot(std::shared_ptr<ClientLimiter> limiter, std::string client)
      : limiter_(std::move(limiter)), client_(std::move(client)) {}
  ClientSlot(const ClientSlot&) = delete;
  ClientSlot& operator=(const ClientSlot&) = delete;
  ~ClientSlot() { limiter_->release(client_); }

 private:
  std::shared_ptr<ClientLimiter> limiter_;
  std::string client_;
};

}  // namespace flexmbd::server
