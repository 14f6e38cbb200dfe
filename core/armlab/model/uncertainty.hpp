#pragma once
#include <string>
#include <vector>

namespace armlab {

/// How the plant differs from the nominal model the controller sees (thesis C1, C2; §4.6.1, §4.14, §5.5).
struct ModelUncertainty {
  /// All link masses +x %. With each link's inertia scaling with its mass, every lumped parameter scales (C1).
  double massPercent = 0.0;
  /// Per-link mass change in % (added to massPercent); needs physical link parameters (C1). Empty: none.
  std::vector<double> linkMassPercent;
  double viscousPercent = 0.0;  ///< viscous friction v_i +x % (C2)
  double coulombPercent = 0.0;  ///< Coulomb friction p_i +x % (C2)
  double payloadMass = 0.0;     ///< point mass at the tip (kg)
  bool any() const {
    bool links = false;
    for (double x : linkMassPercent) links = links || x != 0.0;
    return massPercent != 0.0 || links || viscousPercent != 0.0 || coulombPercent != 0.0 || payloadMass != 0.0;
  }
};

/// Throws InputError naming the field unless every value is finite, no scale falls to or below zero and
/// linkMassPercent is empty or has one value per link. Shared by every model's perturbed().
void validateUncertainty(const ModelUncertainty& uncertainty, int links);

/// The mass scale 1 + (massPercent + linkMassPercent[i]) / 100 of link i (0-based).
double linkMassScale(const ModelUncertainty& uncertainty, int link);

}  // namespace armlab
