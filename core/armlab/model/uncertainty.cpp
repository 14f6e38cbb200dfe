#include "armlab/model/uncertainty.hpp"

#include <cmath>

#include "armlab/util/error.hpp"

namespace armlab {

void validateUncertainty(const ModelUncertainty& u, int links) {
  require(std::isfinite(u.massPercent) && u.massPercent > -100.0, "perturbation: mass_percent must be > -100");
  require(std::isfinite(u.viscousPercent) && u.viscousPercent >= -100.0,
          "perturbation: viscous_percent must be >= -100");
  require(std::isfinite(u.coulombPercent) && u.coulombPercent >= -100.0,
          "perturbation: coulomb_percent must be >= -100");
  require(std::isfinite(u.payloadMass) && u.payloadMass >= 0.0, "perturbation: payload mass must be >= 0");
  require(u.linkMassPercent.empty() || static_cast<int>(u.linkMassPercent.size()) == links,
          "perturbation: link_mass_percent needs one value per link (" + std::to_string(links) + ")");
  for (int i = 0; i < links; ++i) {
    require(std::isfinite(linkMassScale(u, i)) && linkMassScale(u, i) > 0.0,
            "perturbation: link " + std::to_string(i + 1) + " mass change must stay above -100 %");
  }
}

double linkMassScale(const ModelUncertainty& u, int link) {
  const double extra = u.linkMassPercent.empty() ? 0.0 : u.linkMassPercent[static_cast<std::size_t>(link)];
  return 1.0 + (u.massPercent + extra) / 100.0;
}

}  // namespace armlab
