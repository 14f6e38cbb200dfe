#pragma once
// The display-side history of a run: a fixed number of time bins shared by several channels, each bin holding the
// min and max of the samples it covers. When full, neighbouring bins merge pairwise and new bins cover twice as
// many samples, so memory stays bounded over any run length while spikes stay visible (decimation.hpp). The full
// rate data stays in the simulator's Recording for export.
#include <cstddef>
#include <vector>

#include "armlab/widgets/decimation.hpp"

namespace armlab::widgets {

class SeriesHistory {
 public:
  /// `capacity`: maximum number of bins (even, ≥ 4).
  explicit SeriesHistory(int channels = 0, std::size_t capacity = std::size_t{1} << 16);
  /// Copies keep the full reservation: a copied std::vector has capacity == size, and the bins growing by doubling
  /// later (reallocating 17 vectors of 8192 → 16384 doubles per run in one frame) made 10–17 ms GUI updates at
  /// t = 8.2 s and 16.4 s. No allocation happens in append() before capacity() bins.
  SeriesHistory(const SeriesHistory& other);
  SeriesHistory& operator=(const SeriesHistory& other);
  SeriesHistory(SeriesHistory&&) noexcept = default;
  SeriesHistory& operator=(SeriesHistory&&) noexcept = default;
  void reset(int channels);
  /// Appends one sample at time t (not earlier than the last); `values` has channels() entries.
  void append(double t, const double* values);
  void clear();
  /// Compacts now if at least `bins` bins are in use; returns whether it did. An owner of several histories that
  /// fill together (the compared runs) spreads their compactions over frames with it: four at once took 5–14 ms.
  bool compactIfAtLeast(std::size_t bins);

  int channels() const { return channels_; }
  std::size_t size() const { return time_.size(); }
  std::size_t capacity() const { return capacity_; }
  /// Raw samples per bin (1 until the first compaction).
  std::size_t samplesPerBin() const { return samplesPerBin_; }
  bool empty() const { return time_.empty(); }
  double firstTime() const { return time_.front(); }
  double lastTime() const { return lastTime_; }
  /// The last raw value appended on `channel`.
  double lastValue(int channel) const { return lastValues_[static_cast<std::size_t>(channel)]; }
  SampleView view(int channel) const;
  /// Bytes held by the bins (reserved storage).
  std::size_t memoryBytes() const;

 private:
  void compact();
  void reserveBins();
  int channels_ = 0;
  std::size_t capacity_;
  std::size_t samplesPerBin_ = 1;
  std::size_t samplesInLastBin_ = 0;
  double lastTime_ = 0.0;
  std::vector<double> time_;
  std::vector<std::vector<double>> minimum_, maximum_;
  std::vector<double> lastValues_;
};

}  // namespace armlab::widgets
