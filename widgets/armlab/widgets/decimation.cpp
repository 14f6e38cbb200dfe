#include "armlab/widgets/decimation.hpp"

#include <algorithm>
#include <cmath>

namespace armlab::widgets {

QList<QPointF> decimateMinMax(const SampleView& samples, double t0, double t1, int columns, double flatTolerance) {
  QList<QPointF> points;
  if (samples.size == 0 || columns <= 0 || !(t1 > t0)) return points;
  const double* begin = samples.time;
  const double* end = samples.time + samples.size;
  std::size_t first = static_cast<std::size_t>(std::lower_bound(begin, end, t0) - begin);
  std::size_t last = static_cast<std::size_t>(std::upper_bound(begin, end, t1) - begin);  // one past
  if (first > 0) --first;
  if (last < samples.size) ++last;
  if (first >= last) return points;
  points.reserve(static_cast<qsizetype>(std::min<std::size_t>(last - first, 2 * static_cast<std::size_t>(columns) + 4)));

  const double columnWidth = (t1 - t0) / columns;
  std::size_t i = first;
  while (i < last) {
    // Samples outside [t0, t1] (the edge neighbours) each get their own column.
    const double t = samples.time[i];
    const long column = static_cast<long>(std::floor((t - t0) / columnWidth));
    // Samples clearly before the column's end are in it without a division; only those near the edge take the
    // exact floor() test, so the grouping is the same as floor((t - t0) / width) for every sample.
    const double surelyInside = t0 + (static_cast<double>(column) + 1.0 - 1e-6) * columnWidth;
    const auto inColumn = [&](double time) {
      return time < surelyInside || static_cast<long>(std::floor((time - t0) / columnWidth)) == column;
    };
    std::size_t j = i;
    double low = samples.minimum[i], high = samples.maximum[i];
    std::size_t lowAt = i, highAt = i;
    while (j + 1 < last && inColumn(samples.time[j + 1])) {
      ++j;
      if (samples.minimum[j] < low) low = samples.minimum[j], lowAt = j;
      if (samples.maximum[j] > high) high = samples.maximum[j], highAt = j;
    }
    if (i == j && low == high) {
      points.append(QPointF(t, low));
    } else if (high - low <= flatTolerance) {
      points.append(QPointF(samples.time[i], 0.5 * (low + high)));
    } else if (lowAt <= highAt) {
      points.append(QPointF(samples.time[lowAt], low));
      points.append(QPointF(samples.time[highAt], high));
    } else {
      points.append(QPointF(samples.time[highAt], high));
      points.append(QPointF(samples.time[lowAt], low));
    }
    i = j + 1;
  }
  return points;
}

}  // namespace armlab::widgets
