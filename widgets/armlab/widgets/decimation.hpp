#pragma once
// Display decimation (style.md §5): one min/max pair per pixel column keeps spikes visible while a chart never
// holds more than about two points per pixel. The recording and the CSV keep the full rate.
#include <QList>
#include <QPointF>
#include <cstddef>

namespace armlab::widgets {

/// Samples to decimate: times in increasing order and, per sample, the lowest and highest value it stands for
/// (equal for a raw sample; a bin of an already-compacted history has both).
struct SampleView {
  const double* time = nullptr;
  const double* minimum = nullptr;
  const double* maximum = nullptr;
  std::size_t size = 0;
};

/// The samples with time in [t0, t1] (plus one on each side, so lines reach the edges) as at most ~2·columns
/// points: per pixel column the first-in-time of (min, max) then the other, or a single point when the column's
/// spread is below `flatTolerance` (data units; 0 keeps every pair). Columns without samples give no point.
QList<QPointF> decimateMinMax(const SampleView& samples, double t0, double t1, int columns, double flatTolerance = 0.0);

}  // namespace armlab::widgets
