#include "sectornav/core/length_text.hpp"

#include <algorithm>
#include <cstdio>

namespace sectornav {

int length_decimals(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::Metre:
      return 3;
    case LengthUnit::Centimetre:
      return 1;
    case LengthUnit::Millimetre:
      return 0;
    case LengthUnit::Inch:
      return 2;
    case LengthUnit::Foot:
      return 3;
  }
  return 3;
}

namespace {
std::string number(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", std::max(0, decimals), v);
  return buf;
}
}  // namespace

std::string format_length(double metres, LengthUnit unit, int extra) {
  return number(metres / metres_per(unit), length_decimals(unit) + extra) + " " + unit_name(unit);
}

std::string format_point(Vec2 p, LengthUnit unit) {
  const int d = length_decimals(unit) - 1;
  // Appended piece by piece: "(" + std::string trips g++ 12's -Wrestrict
  // false positive at -O3.
  std::string out = "(";
  out += number(p.x / metres_per(unit), d);
  out += ", ";
  out += number(p.y / metres_per(unit), d);
  out += ")";
  return out;
}

}  // namespace sectornav
