#include "access.h"

#include <arpa/inet.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <stdexcept>

namespace flexmbd::server {

bool isLoopback(const std::string& address) {
  std::string a = address;
  std::transform(a.begin(), a.end(), a.begin(), [](unsigned char c) { return std::tolower(c); });
  if (a.size() > 2 && a.front() == '[' && a.back() == ']') a = a.substr(1, a.size() - 2);
  if (a == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, a.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, a.c_str(), &v6) != 1) return false;
  if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
  return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;
}

std::string generateToken() {
  std::ifstream in("/dev/urandom", std::ios::binary);
  unsigned char bytes[16];
  if (!in.read(reinterpret_cast<char*>(bytes), sizeof bytes))
    throw std::runtime_error("cannot read /dev/urandom for an access token");
  static const char* hex = "0123456789abcdef";
  std::string token;
  for (unsigned char b : bytes) {
    token += hex[b >> 4];
    token += hex[b & 15];
  }
  return token;
}

bool sameToken(const std::string& given, const std::string& expected) {
  // Every position of the longer string is read, whatever differs first.
  const std::size_t n = std::max(given.size(), expected.size());
  std::uint8_t diff = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const auto g = static_cast<std::uint8_t>(i < given.size() ? given[i] : 0);
    const auto e = static_cast<std::uint8_t>(i < expected.size() ? expected[i] : 0);
    diff |= static_cast<std::uint8_t>(g ^ e);
  }
  return diff == 0 && !expected.empty();
}

std::string bearerToken(const std::string& authorization) {
  const std::string scheme = "bearer ";
  if (authorization.size() <= scheme.size()) return "";
  for (std::size_t i = 0; i < scheme.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(authorization[i])) != scheme[i]) return "";
  std::string token = authorization.substr(scheme.size());
  token.erase(0, token.find_first_not_of(' '));
  token.erase(token.find_last_not_of(' ') + 1);
  return token;
}

std::string pageUrl(const std::string& bind, int port, const std::string& token) {
  std::string host = bind;
  if (host == "0.0.0.0" || host == "::" || host == "[::]") {
    char name[256] = {};
    host = gethostname(name, sizeof name - 1) == 0 && name[0] ? name : "localhost";
  } else if (host.find(':') != std::string::npos && host.front() != '[') {
    host = "[" + host + "]";
  }
  std::string url = "http://" + host + ":" + std::to_string(port) + "/";
  return token.empty() ? url : url + "?token=" + token;
}

bool ClientLimiter::acquire(const std::string& client) {
  std::lock_guard<std::mutex> l(m_);
  std::size_t& n = in_flight_[client];
  if (n >= limit_) {
    if (n == 0) in_flight_.erase(client);
    return false;
  }
  ++n;
  return true;
}

void ClientLimiter::release(const std::string& client) {
  std::lock_guard<std::mutex> l(m_);
  const auto it = in_flight_.find(client);
  if (it == in_flight_.end()) return;
  if (--it->second == 0) in_flight_.erase(it);
}

std::size_t ClientLimiter::inFlight(const std::string& client) const {
  std::lock_guard<std::mutex> l(m_);
  const auto it = in_flight_.find(client);
  return it == in_flight_.end() ? 0 : it->second;
}

std::size_t ClientLimiter::clients() const {
  std::lock_guard<std::mutex> l(m_);
  return in_flight_.size();
}

}  // namespace flexmbd::server
