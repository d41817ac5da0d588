// libFuzzer target for the ARCOS packet reader and every decoder behind it:
// arbitrary bytes, fed in arbitrary chunks, must never crash, hang or read
// out of bounds, and every packet returned must carry a valid checksum.
// Built with clang (-fsanitize=fuzzer,address,undefined) by tests/fuzz.cmake.

#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "sectornav/arcos/codec.hpp"

using namespace sectornav::robot::arcos;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  PacketReader reader;
  std::size_t at = 0;
  // The first byte chooses the chunk size, so partial packets are exercised.
  const std::size_t chunk = size > 0 ? 1 + data[0] % 64 : 1;
  while (at < size) {
    const std::size_t n = std::min(chunk, size - at);
    reader.feed(std::span<const std::uint8_t>(data + at, n));
    at += n;
    while (auto p = reader.next()) {
      if (p->body.empty()) std::abort();
      const Bytes again = frame(p->body);  // a packet re-encodes to a valid frame
      PacketReader check;
      check.feed(again);
      if (!check.next()) std::abort();
      std::string err;
      (void)decode_command(*p, &err);
      if (auto s = decode_sip(*p, &err)) {
        PacketReader r2;
        r2.feed(encode_sip(*s));
        auto back = r2.next();
        if (!back || !decode_sip(*back)) std::abort();
      }
      (void)decode_config(*p, &err);
      (void)decode_sync2_reply(*p);
    }
    if (reader.buffered() > 4096) std::abort();  // memory stays bounded
  }
  return 0;
}
