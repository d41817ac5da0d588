#include "sectornav/core/units.hpp"

namespace sectornav {

std::optional<LengthUnit> parse_length_unit(std::string_view t) {
  if (t == "m") return LengthUnit::Metre;
  if (t == "cm") return LengthUnit::Centimetre;
  if (t == "mm") return LengthUnit::Millimetre;
  if (t == "inch") return LengthUnit::Inch;
  if (t == "ft") return LengthUnit::Foot;
  return std::nullopt;
}

double metres_per(LengthUnit u) {
  switch (u) {
    case LengthUnit::Metre:
      return 1.0;
    case LengthUnit::Centimetre:
      return 0.01;
    case LengthUnit::Millimetre:
      return 0.001;
    case LengthUnit::Inch:
      return 0.0254;
    case LengthUnit::Foot:
      return 0.3048;
  }
  return 1.0;
}

const char* unit_name(LengthUnit u) {
  switch (u) {
    case LengthUnit::Metre:
      return "m";
    case LengthUnit::Centimetre:
      return "cm";
    case LengthUnit::Millimetre:
      return "mm";
    case LengthUnit::Inch:
      return "inch";
    case LengthUnit::Foot:
      return "ft";
  }
  return "m";
}

}  // namespace sectornav
