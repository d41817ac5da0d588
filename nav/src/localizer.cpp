#include "sectornav/nav/localizer.hpp"

#include <stdexcept>

#include "sectornav/nav/ekf_localizer.hpp"
#include "sectornav/nav/mcl.hpp"
#include "sectornav/nav/sector_localizer.hpp"

namespace sectornav::nav {

std::unique_ptr<Localizer> make_localizer(std::string_view name, const sectors::SectorMap& map,
                                          const LocalizerDef& def, const MclDef& mcl,
                                          const LikelihoodField* field) {
  if (name == "sectors") return std::make_unique<SectorLocalizer>(map, def);
  if (name == "ekf") return std::make_unique<EkfLocalizer>(map, def);
  MclDef d = mcl;
  if (name == "mcl") {
    d.model = MclDef::Model::Sectors;
  } else if (name == "mcl-raycast") {
    d.model = MclDef::Model::RayCast;
  } else if (name == "mcl-field") {
    d.model = MclDef::Model::LikelihoodField;
  } else {
    std::string known;
    for (const std::string& n : localizer_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown localization method '" + std::string(name) +
                                "' (expected " + known + ")");
  }
  return std::make_unique<Mcl>(map, d, field);
}

}  // namespace sectornav::nav
