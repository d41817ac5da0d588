#pragma once
/// \file
/// The length units of scenario files and their names.

#include <optional>
#include <string_view>

namespace sectornav {

/// Length units a scenario file may use.
enum class LengthUnit { Metre, Centimetre, Millimetre, Inch, Foot };

/// Parses "m", "cm", "mm", "inch" or "ft"; std::nullopt otherwise.
std::optional<LengthUnit> parse_length_unit(std::string_view text);
/// Metres per one unit (e.g. 0.0254 for inches).
double metres_per(LengthUnit unit);
/// The spelling used in scenario files ("inch", ...).
const char* unit_name(LengthUnit unit);

}  // namespace sectornav
