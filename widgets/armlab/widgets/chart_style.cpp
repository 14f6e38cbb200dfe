#include "armlab/widgets/chart_style.hpp"

#include <vector>

#include "armlab/control/registry.hpp"

namespace armlab::widgets {

QColor controllerColour(const std::string& kind, int occurrence) {
  // Tableau 10 without its grey, then a few more distinct hues; one per kind in the registry's (UI) order, which
  // only grows at the end, so a kind keeps its colour.
  static const std::vector<QColor> palette{QColor("#1f77b4"), QColor("#d62728"), QColor("#2ca02c"), QColor("#ff7f0e"),
                                           QColor("#9467bd"), QColor("#8c564b"), QColor("#e377c2"), QColor("#17becf"),
                                           QColor("#bcbd22"), QColor("#393b79"), QColor("#637939"), QColor("#843c39"),
                                           QColor("#7b4173"), QColor("#3182bd"), QColor("#e6550d"), QColor("#31a354")};
  const auto& kinds = controllerKinds();
  for (std::size_t i = 0; i < kinds.size(); ++i)
    if (kinds[i].kind == kind) {
      const QColor base = palette[i % palette.size()];
      return occurrence <= 0 ? base : base.darker(100 + 45 * occurrence);
    }
  return QColor(Qt::gray).darker(100 + 45 * std::max(0, occurrence));
}

QColor desiredColour() { return QColor(20, 20, 20); }

}  // namespace armlab::widgets
