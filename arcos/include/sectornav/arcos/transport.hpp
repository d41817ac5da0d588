#pragma once
/// \file
/// Byte transports for ARCOS: a TCP connection, a serial line (termios raw
/// mode) or any file descriptor (a pseudo-terminal), behind one small
/// interface whose every blocking call has a timeout. Also the server ends:
/// a TCP listener and a pseudo-terminal pair.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

namespace sectornav::robot {

/// The link is broken (closed by the peer, an I/O error, a write that timed
/// out) or could not be opened.
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A bidirectional byte stream. Not copyable.
class Transport {
 public:
  Transport() = default;
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;
  virtual ~Transport() = default;

  /// Reads what is available, waiting at most `timeout_s` for the first
  /// byte. Returns the byte count, 0 on timeout. Throws TransportError when
  /// the peer has closed or on an error.
  virtual std::size_t read(std::span<std::uint8_t> into, double timeout_s) = 0;
  /// Writes everything within `timeout_s` or throws TransportError.
  virtual void write(std::span<const std::uint8_t> bytes, double timeout_s) = 0;
  /// Changes the line speed (serial lines; others ignore it).
  virtual void set_baud(int baud) { (void)baud; }
  /// e.g. "tcp:127.0.0.1:8101".
  virtual std::string describe() const = 0;
};

/// A transport over an open file descriptor, which it owns and closes.
class FdTransport : public Transport {
 public:
  FdTransport(int fd, std::string description, bool serial = false);
  ~FdTransport() override;
  std::size_t read(std::span<std::uint8_t> into, double timeout_s) override;
  void write(std::span<const std::uint8_t> bytes, double timeout_s) override;
  void set_baud(int baud) override;
  std::string describe() const override { return description_; }
  int fd() const { return fd_; }

 private:
  int fd_;
  std::string description_;
  bool serial_;
  bool socket_ = false;
};

/// Where to connect: "tcp:HOST:PORT" or "serial:DEVICE[:BAUD]".
struct Endpoint {
  enum class Kind { Tcp, Serial };
  Kind kind = Kind::Tcp;
  std::string host;  ///< Host name or address (TCP), device path (serial).
  int port = 0;      ///< TCP port.
  int baud = 9600;   ///< Serial: the rate to switch to after connecting (9600: stay).
};
/// True for the rates HOSTBAUD can select (9600 to 115200).
bool host_baud_supported(int baud);
/// Parses an endpoint; throws std::invalid_argument with a message naming
/// the part at fault.
Endpoint parse_endpoint(const std::string& text);

/// Connects to a TCP server within `timeout_s` (TCP_NODELAY set).
std::unique_ptr<FdTransport> connect_tcp(const std::string& host, int port, double timeout_s);
/// Opens a serial device in raw mode, 8N1, no flow control, at `baud`.
std::unique_ptr<FdTransport> open_serial(const std::string& device, int baud);
/// Opens what an endpoint names (serial lines at 9600 baud, as ARCOS connects).
std::unique_ptr<FdTransport> open_endpoint(const Endpoint& e, double timeout_s);

/// A listening TCP socket. Not copyable.
class TcpListener {
 public:
  /// Binds and listens; port 0 picks a free port. Throws TransportError.
  TcpListener(const std::string& host, int port);
  ~TcpListener();
  TcpListener(const TcpListener&) = delete;
  TcpListener& operator=(const TcpListener&) = delete;
  /// The next connection, or nullptr after `timeout_s`.
  std::unique_ptr<FdTransport> accept(double timeout_s);
  int port() const { return port_; }
  const std::string& host() const { return host_; }

 private:
  int fd_ = -1;
  std::string host_;
  int port_ = 0;
};

/// A pseudo-terminal in raw mode: the master end as a transport, and the
/// path of the slave end that a serial client opens.
struct PseudoTerminal {
  std::unique_ptr<FdTransport> master;
  std::string slave_path;
};
PseudoTerminal open_pseudo_terminal();

}  // namespace sectornav::robot
