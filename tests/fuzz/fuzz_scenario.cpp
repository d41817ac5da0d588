// libFuzzer target: the scenario loader on arbitrary text. Every input is
// either a scenario or a ScenarioError located in the file (line and column
// from 1); any other exception, a crash, a hang or a sanitizer report is a
// finding. Each finding becomes a test in tests/test_loader.cpp.

#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)sectornav::parse_scenario(text, "fuzz.yaml");
  } catch (const sectornav::ScenarioError& e) {
    if (e.file() != "fuzz.yaml" || e.line() < 1 || e.column() < 1 || e.message().empty())
      std::abort();  // an unlocated message
  }
  return 0;
}
