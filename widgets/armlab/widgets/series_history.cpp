#include "armlab/widgets/series_history.hpp"

#include <algorithm>
#include <utility>

namespace armlab::widgets {

SeriesHistory::SeriesHistory(int channels, std::size_t capacity) : capacity_(std::max<std::size_t>(4, capacity & ~std::size_t{1})) {
  reset(channels);
}

SeriesHistory::SeriesHistory(const SeriesHistory& other)
    : channels_(other.channels_),
      capacity_(other.capacity_),
      samplesPerBin_(other.samplesPerBin_),
      samplesInLastBin_(other.samplesInLastBin_),
      lastTime_(other.lastTime_),
      time_(other.time_),
      minimum_(other.minimum_),
      maximum_(other.maximum_),
      lastValues_(other.lastValues_) {
  reserveBins();
}

SeriesHistory& SeriesHistory::operator=(const SeriesHistory& other) {
  if (this != &other) {
    SeriesHistory copy(other);
    *this = std::move(copy);
  }
  return *this;
}

void SeriesHistory::reserveBins() {
  time_.reserve(capacity_);
  for (auto& bins : minimum_) bins.reserve(capacity_);
  for (auto& bins : maximum_) bins.reserve(capacity_);
}

void SeriesHistory::reset(int channels) {
  channels_ = channels;
  minimum_.assign(static_cast<std::size_t>(channels), {});
  maximum_.assign(static_cast<std::size_t>(channels), {});
  lastValues_.assign(static_cast<std::size_t>(channels), 0.0);
  time_.clear();
  reserveBins();
  samplesPerBin_ = 1;
  samplesInLastBin_ = 0;
}

void SeriesHistory::clear() { reset(channels_); }

void SeriesHistory::append(double t, const double* values) {
  lastTime_ = t;
  for (int c = 0; c < channels_; ++c) lastValues_[static_cast<std::size_t>(c)] = values[c];
  if (!time_.empty() && samplesInLastBin_ < samplesPerBin_) {
    for (std::size_t c = 0; c < static_cast<std::size_t>(channels_); ++c) {
      minimum_[c].back() = std::min(minimum_[c].back(), values[c]);
      maximum_[c].back() = std::max(maximum_[c].back(), values[c]);
    }
    ++samplesInLastBin_;
    return;
  }
  if (time_.size() == capacity_) compact();
  time_.push_back(t);
  for (std::size_t c = 0; c < static_cast<std::size_t>(channels_); ++c) {
    minimum_[c].push_back(values[c]);
    maximum_[c].push_back(values[c]);
  }
  samplesInLastBin_ = 1;
}

bool SeriesHistory::compactIfAtLeast(std::size_t bins) {
  if (time_.size() < std::max<std::size_t>(bins, 2)) return false;
  compact();
  return true;
}

void SeriesHistory::compact() {
  // Bins 2i and 2i+1 merge into bin i; an odd last bin (an early compaction) moves on alone, still partly filled.
  const std::size_t bins = time_.size(), pairs = bins / 2;
  const bool oddLast = bins % 2 == 1;
  for (std::size_t i = 0; i < pairs; ++i) time_[i] = time_[2 * i];
  if (oddLast) time_[pairs] = time_[bins - 1];
  time_.resize(pairs + (oddLast ? 1 : 0));
  for (std::size_t c = 0; c < static_cast<std::size_t>(channels_); ++c) {
    for (std::size_t i = 0; i < pairs; ++i) {
      minimum_[c][i] = std::min(minimum_[c][2 * i], minimum_[c][2 * i + 1]);
      maximum_[c][i] = std::max(maximum_[c][2 * i], maximum_[c][2 * i + 1]);
    }
    if (oddLast) {
      minimum_[c][pairs] = minimum_[c][bins - 1];
      maximum_[c][pairs] = maximum_[c][bins - 1];
    }
    minimum_[c].resize(time_.size());
    maximum_[c].resize(time_.size());
  }
  // The new last bin holds its own samples, plus a full old bin's if it was merged with one.
  if (!oddLast) samplesInLastBin_ += samplesPerBin_;
  samplesPerBin_ *= 2;
}

SampleView SeriesHistory::view(int channel) const {
  const auto c = static_cast<std::size_t>(channel);
  return SampleView{time_.data(), minimum_[c].data(), maximum_[c].data(), time_.size()};
}

std::size_t SeriesHistory::memoryBytes() const {
  std::size_t bytes = time_.capacity() * sizeof(double);
  for (std::size_t c = 0; c < minimum_.size(); ++c)
    bytes += (minimum_[c].capacity() + maximum_[c].capacity()) * sizeof(double);
  return bytes;
}

}  // namespace armlab::widgets
