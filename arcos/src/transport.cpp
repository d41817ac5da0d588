#include "sectornav/arcos/transport.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace sectornav::robot {

namespace {

std::string errno_text() {
  return std::strerror(errno);
}

int poll_ms(double timeout_s) {
  if (timeout_s <= 0.0) return 0;
  return static_cast<int>(std::ceil(std::min(timeout_s, 3600.0) * 1000.0));
}

speed_t speed_of(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
  }
  throw TransportError("unsupported baud rate " + std::to_string(baud) +
                       " (expected 9600, 19200, 38400, 57600 or 115200)");
}

void make_raw(int fd, int baud, const std::string& what) {
  termios t{};
  if (tcgetattr(fd, &t) != 0) throw TransportError(what + ": not a terminal: " + errno_text());
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB | PARENB);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, speed_of(baud));
  cfsetospeed(&t, speed_of(baud));
  if (tcsetattr(fd, TCSANOW, &t) != 0)
    throw TransportError(what + ": cannot set raw mode: " + errno_text());
}

void set_nonblocking(int fd) {
  const int flags = fcntl(fd, F_GETFL, 0);
  fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

}  // namespace

FdTransport::FdTransport(int fd, std::string description, bool serial)
    : fd_(fd), description_(std::move(description)), serial_(serial) {
  set_nonblocking(fd_);
  int type = 0;
  socklen_t len = sizeof type;
  socket_ = getsockopt(fd_, SOL_SOCKET, SO_TYPE, &type, &len) == 0;
}

FdTransport::~FdTransport() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t FdTransport::read(std::span<std::uint8_t> into, double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, poll_ms(timeout_s));
  if (r < 0) {
    if (errno == EINTR) return 0;
    throw TransportError(description_ + ": poll failed: " + errno_text());
  }
  if (r == 0) return 0;
  const ssize_t n = ::read(fd_, into.data(), into.size());
  if (n > 0) return static_cast<std::size_t>(n);
  if (n == 0) throw TransportError(description_ + ": closed by the other end");
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
  // A pseudo-terminal whose other end is closed reports EIO.
  throw TransportError(description_ + ": read failed: " + errno_text());
}

void FdTransport::write(std::span<const std::uint8_t> bytes, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::size_t done = 0;
  while (done < bytes.size()) {
    // MSG_NOSIGNAL: a peer that has gone is an error to report, not a SIGPIPE.
    const ssize_t n = socket_ ? ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL)
                              : ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
      throw TransportError(description_ + ": write failed: " + errno_text());
    const double left =
        std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0.0) throw TransportError(description_ + ": write timed out");
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, poll_ms(left));
  }
}

void FdTransport::set_baud(int baud) {
  if (serial_) make_raw(fd_, baud, description_);
}

Endpoint parse_endpoint(const std::string& text) {
  Endpoint e;
  auto number = [&](const std::string& s, const char* what) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || s.empty())
      throw std::invalid_argument("'" + text + "': " + what + " '" + s + "' is not a number");
    return v;
  };
  if (text.rfind("tcp:", 0) == 0) {
    const std::string rest = text.substr(4);
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0)
      throw std::invalid_argument("'" + text + "': expected tcp:HOST:PORT");
    e.kind = Endpoint::Kind::Tcp;
    e.host = rest.substr(0, colon);
    e.port = number(rest.substr(colon + 1), "port");
    if (e.port <= 0 || e.port > 65535)
      throw std::invalid_argument("'" + text + "': port must be 1 to 65535");
    return e;
  }
  if (text.rfind("serial:", 0) == 0) {
    std::string rest = text.substr(7);
    e.kind = Endpoint::Kind::Serial;
    const auto colon = rest.rfind(':');
    if (colon != std::string::npos) {
      e.baud = number(rest.substr(colon + 1), "baud rate");
      rest = rest.substr(0, colon);
      if (host_baud_supported(e.baud) == false)
        throw std::invalid_argument("'" + text +
                                    "': baud must be 9600, 19200, 38400, 57600 or 115200");
    }
    if (rest.empty()) throw std::invalid_argument("'" + text + "': expected serial:DEVICE[:BAUD]");
    e.host = rest;
    return e;
  }
  throw std::invalid_argument("'" + text + "': expected tcp:HOST:PORT or serial:DEVICE[:BAUD]");
}

bool host_baud_supported(int baud) {
  return baud == 9600 || baud == 19200 || baud == 38400 || baud == 57600 || baud == 115200;
}

std::unique_ptr<FdTransport> connect_tcp(const std::string& host, int port, double timeout_s) {
  const std::string what = "tcp:" + host + ":" + std::to_string(port);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (const int rc = getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res); rc != 0)
    throw TransportError(what + ": cannot resolve host: " + gai_strerror(rc));
  std::string last_error = "no address";
  for (addrinfo* a = res; a; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    set_nonblocking(fd);
    int rc = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      rc = ::poll(&p, 1, poll_ms(timeout_s)) == 1 ? 0 : -1;
      int err = 0;
      socklen_t len = sizeof err;
      if (rc == 0) getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      if (rc != 0) {
        last_error = "timed out";
      } else if (err != 0) {
        last_error = std::strerror(err);
        rc = -1;
      }
    } else if (rc != 0) {
      last_error = errno_text();
    }
    if (rc == 0) {
      const int one = 1;
      setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      freeaddrinfo(res);
      return std::make_unique<FdTransport>(fd, what);
    }
    ::close(fd);
  }
  freeaddrinfo(res);
  throw TransportError(what + ": cannot connect: " + last_error);
}

std::unique_ptr<FdTransport> open_serial(const std::string& device, int baud) {
  const std::string what = "serial:" + device;
  const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw TransportError(what + ": cannot open: " + errno_text());
  try {
    make_raw(fd, baud, what);
  } catch (...) {
    ::close(fd);
    throw;
  }
  return std::make_unique<FdTransport>(fd, what, true);
}

std::unique_ptr<FdTransport> open_endpoint(const Endpoint& e, double timeout_s) {
  if (e.kind == Endpoint::Kind::Tcp) return connect_tcp(e.host, e.port, timeout_s);
  return open_serial(e.host, 9600);
}

TcpListener::TcpListener(const std::string& host, int port) : host_(host) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* res = nullptr;
  if (const int rc = getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res); rc != 0)
    throw TransportError("tcp:" + host + ": cannot resolve: " + gai_strerror(rc));
  fd_ = ::socket(res->ai_family, res->ai_socktype | SOCK_CLOEXEC, res->ai_protocol);
  const int one = 1;
  if (fd_ >= 0) setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (fd_ < 0 || ::bind(fd_, res->ai_addr, res->ai_addrlen) != 0 || ::listen(fd_, 4) != 0) {
    const std::string err = errno_text();
    freeaddrinfo(res);
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    throw TransportError("tcp:" + host + ":" + std::to_string(port) + ": cannot listen: " + err);
  }
  freeaddrinfo(res);
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = addr.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port)
                                     : ntohs(reinterpret_cast<sockaddr_in*>(&addr)->sin_port);
  set_nonblocking(fd_);
}

TcpListener::~TcpListener() {
  if (fd_ >= 0) ::close(fd_);
}

std::unique_ptr<FdTransport> TcpListener::accept(double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, poll_ms(timeout_s)) != 1) return nullptr;
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  const int fd = ::accept4(fd_, reinterpret_cast<sockaddr*>(&addr), &len, SOCK_CLOEXEC);
  if (fd < 0) return nullptr;
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  char name[INET6_ADDRSTRLEN] = "?";
  int peer_port = 0;
  if (addr.ss_family == AF_INET) {
    const auto* a = reinterpret_cast<sockaddr_in*>(&addr);
    inet_ntop(AF_INET, &a->sin_addr, name, sizeof name);
    peer_port = ntohs(a->sin_port);
  }
  return std::make_unique<FdTransport>(
      fd, "tcp client " + std::string(name) + ":" + std::to_string(peer_port));
}

PseudoTerminal open_pseudo_terminal() {
  const int fd = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (fd < 0 || ::grantpt(fd) != 0 || ::unlockpt(fd) != 0)
    throw TransportError("cannot create a pseudo-terminal: " + errno_text());
  char name[128];
  if (::ptsname_r(fd, name, sizeof name) != 0)
    throw TransportError("cannot name the pseudo-terminal: " + errno_text());
  make_raw(fd, 9600, "pseudo-terminal");
  PseudoTerminal pt;
  pt.slave_path = name;
  pt.master = std::make_unique<FdTransport>(fd, std::string("pty ") + name, true);
  return pt;
}

}  // namespace sectornav::robot
