#pragma once
/// \file
/// Lengths as people read them: in a scenario's unit, with the precision that
/// unit needs to show about a millimetre (m: 3 decimals, cm: 1, mm: 0,
/// inch: 2, ft: 3). Every printed length of the command line, the pictures
/// and the report goes through here, so that one run reads the same
/// everywhere.

#include <string>

#include "sectornav/core/geometry.hpp"
#include "sectornav/core/units.hpp"

namespace sectornav {

/// Decimals that show about a millimetre in `unit`.
int length_decimals(LengthUnit unit);

/// "12.34 inch": `metres` in `unit`, length_decimals(unit) + `extra` decimals
/// (never fewer than 0).
std::string format_length(double metres, LengthUnit unit, int extra = 0);

/// "(12.3, 45.6)": a point in `unit` with one decimal less than a length (a
/// position, not an error).
std::string format_point(Vec2 p, LengthUnit unit);

}  // namespace sectornav
