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

void SeriesHistory::compact() {
  const std::size_t half = time_.size() / 2;
  for (std::size_t i = 0; i < half; ++i) time_[i] = time_[2 * i];
  time_.resize(half);
  for (std::size_t c = 0; c < static_cast<std::size_t>(channels_); ++c) {
    for (std::size_t i = 0; i < half; ++i) {
      minimum_[c][i] = std::min(minimum_[c][2 * i], minimum_[c][2 * i + 1]);
      maximum_[c][i] = std::max(maximum_[c][2 * i], maximum_[c][2 * i + 1]);
    }
    minimum_[c].resize(half);
    maximum_[c].resize(half);
  }
  samplesPerBin_ *= 2;
  samplesInLastBin_ = samplesPerBin_;  // the merged last bin is full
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
