#pragma once
// One legend for a figure of stacked charts (the replication report's thesis layout, issue 14): every curve's colour,
// dash and full label, wrapped onto as many lines as the width needs. Qt Charts lays its legend out on one line and
// elides what does not fit ("HJI (Table 4.1, printe…"), and three stacked charts repeated the same cut legend three
// times; the figures hide the charts' own legends and draw this strip above them instead.
#include <QWidget>
#include <vector>

#include "armlab/widgets/time_series_chart.hpp"

namespace armlab::widgets {

class LegendStrip : public QWidget {
  Q_OBJECT
 public:
  explicit LegendStrip(std::vector<SeriesStyle> entries, QWidget* parent = nullptr);

  /// Entries shown (those with `inLegend`), in order.
  int entryCount() const;
  /// The lines the entries wrap onto at `width`; every label is drawn whole (a label wider than the strip gets a
  /// line of its own, elided only past the strip's full width).
  int lineCount(int width) const;
  bool hasHeightForWidth() const override { return true; }
  int heightForWidth(int width) const override;
  QSize sizeHint() const override;

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  struct Placed {
    int entry;
    QRect box;  ///< swatch and label
  };
  std::vector<Placed> layout(int width) const;
  int entryWidth(const SeriesStyle& entry) const;

  std::vector<SeriesStyle> entries_;
};

}  // namespace armlab::widgets
