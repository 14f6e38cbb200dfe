// Display decimation and the bounded display history (issue 3, item 2; style.md §5).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "armlab/widgets/decimation.hpp"
#include "armlab/widgets/series_history.hpp"

using armlab::widgets::decimateMinMax;
using armlab::widgets::SampleView;
using armlab::widgets::SeriesHistory;

namespace {
struct Samples {
  std::vector<double> t, y;
  SampleView view() const { return SampleView{t.data(), y.data(), y.data(), t.size()}; }
};
Samples sine(std::size_t n, double dt) {
  Samples s;
  for (std::size_t i = 0; i < n; ++i) {
    s.t.push_back(static_cast<double>(i) * dt);
    s.y.push_back(std::sin(2.0 * s.t.back()));
  }
  return s;
}
}  // namespace

TEST(DecimateMinMax, KeepsAOneSampleSpikeAndAtMostTwoPointsPerColumn) {
  Samples s = sine(20000, 1e-3);
  s.y[12345] = 7.0;
  s.y[4321] = -9.0;
  const auto points = decimateMinMax(s.view(), 0.0, 20.0, 200);
  EXPECT_LE(points.size(), 2 * 200 + 4);
  double high = -1e9, low = 1e9;
  for (const QPointF& p : points) high = std::max(high, p.y()), low = std::min(low, p.y());
  EXPECT_EQ(high, 7.0);
  EXPECT_EQ(low, -9.0);
}

TEST(DecimateMinMax, EachColumnsExtremesMatchABruteForceScan) {
  const Samples s = sine(5000, 2e-3);
  const double t0 = 1.0, t1 = 8.0;
  const int columns = 97;
  const auto points = decimateMinMax(s.view(), t0, t1, columns);
  const double width = (t1 - t0) / columns;
  for (int column = 0; column < columns; ++column) {
    double bruteLow = std::numeric_limits<double>::infinity(), bruteHigh = -bruteLow;
    for (std::size_t i = 0; i < s.t.size(); ++i)
      if (std::floor((s.t[i] - t0) / width) == column) bruteLow = std::min(bruteLow, s.y[i]), bruteHigh = std::max(bruteHigh, s.y[i]);
    double low = std::numeric_limits<double>::infinity(), high = -low;
    for (const QPointF& p : points)
      if (std::floor((p.x() - t0) / width) == column) low = std::min(low, p.y()), high = std::max(high, p.y());
    EXPECT_EQ(low, bruteLow) << "column " << column;
    EXPECT_EQ(high, bruteHigh) << "column " << column;
  }
}

TEST(DecimateMinMax, PointsAreInTimeOrderAndReachPastBothEdges) {
  const Samples s = sine(3000, 1e-2);
  const auto points = decimateMinMax(s.view(), 5.0, 10.0, 50);
  ASSERT_FALSE(points.empty());
  for (qsizetype i = 1; i < points.size(); ++i) EXPECT_LE(points[i - 1].x(), points[i].x());
  EXPECT_LT(points.front().x(), 5.0);
  EXPECT_GT(points.back().x(), 10.0);
}

TEST(DecimateMinMax, FlatColumnsGiveOnePoint) {
  const Samples s = sine(10000, 1e-3);
  const auto exact = decimateMinMax(s.view(), 0.0, 10.0, 100, 0.0);
  const auto flat = decimateMinMax(s.view(), 0.0, 10.0, 100, 1.0);  // every column's spread (≤ 0.2) is below 1
  EXPECT_GT(exact.size(), 150);
  EXPECT_LE(flat.size(), 100 + 2);
}

TEST(DecimateMinMax, EmptyOrDegenerateInputGivesNoPoints) {
  const Samples s = sine(10, 1.0);
  EXPECT_TRUE(decimateMinMax(SampleView{}, 0, 1, 10).isEmpty());
  EXPECT_TRUE(decimateMinMax(s.view(), 1, 1, 10).isEmpty());
  EXPECT_TRUE(decimateMinMax(s.view(), 0, 1, 0).isEmpty());
}

TEST(SeriesHistory, MemoryStaysBoundedAndExtremesSurviveCompaction) {
  SeriesHistory history(2, 1024);
  std::size_t bytesWhenFull = 0;
  double values[2];
  for (int i = 0; i < 200000; ++i) {
    const double t = i * 1e-3;
    values[0] = std::sin(t);
    values[1] = i == 123457 ? 50.0 : std::cos(t);
    history.append(t, values);
    if (i == 1024) bytesWhenFull = history.memoryBytes();
  }
  EXPECT_LE(history.size(), 1024u);
  EXPECT_EQ(history.memoryBytes(), bytesWhenFull);
  EXPECT_GE(history.samplesPerBin(), 128u);  // 200000 samples in at most 1024 bins
  const SampleView spike = history.view(1);
  double high = -1e9;
  for (std::size_t i = 0; i < spike.size; ++i) high = std::max(high, spike.maximum[i]);
  EXPECT_EQ(high, 50.0);
  EXPECT_DOUBLE_EQ(history.lastTime(), 199999 * 1e-3);
  EXPECT_DOUBLE_EQ(history.lastValue(0), std::sin(199999 * 1e-3));
  // Bin times stay increasing and cover the run from its start.
  EXPECT_EQ(spike.time[0], 0.0);
  for (std::size_t i = 1; i < spike.size; ++i) EXPECT_LT(spike.time[i - 1], spike.time[i]);
}

// An early compaction (the window spreads the runs' compactions over frames) may meet an odd number of bins: the
// pairs merge, the odd last bin moves on alone and keeps filling to the new bin size.
TEST(SeriesHistory, EarlyCompactionOfAnOddBinCountKeepsEverySample) {
  SeriesHistory history(1, 64);
  for (int i = 0; i < 41; ++i) {
    const double v = (i % 2 ? 1.0 : -1.0) * i;
    history.append(i, &v);
  }
  EXPECT_FALSE(history.compactIfAtLeast(42));
  ASSERT_TRUE(history.compactIfAtLeast(41));
  ASSERT_EQ(history.size(), 21u);
  EXPECT_EQ(history.samplesPerBin(), 2u);
  const SampleView bins = history.view(0);
  for (std::size_t i = 0; i < 20; ++i) {  // bin i = samples 2i (−2i) and 2i + 1 (+(2i + 1))
    EXPECT_EQ(bins.time[i], 2.0 * i);
    EXPECT_EQ(bins.minimum[i], -2.0 * i);
    EXPECT_EQ(bins.maximum[i], 2.0 * i + 1);
  }
  EXPECT_EQ(bins.time[20], 40.0);
  EXPECT_EQ(bins.minimum[20], -40.0);
  // The odd bin holds one sample of two: the next sample joins it, the one after opens a bin.
  const double next = 99.0, after = -7.0;
  history.append(41, &next);
  ASSERT_EQ(history.size(), 21u);
  EXPECT_EQ(history.view(0).maximum[20], 99.0);
  EXPECT_EQ(history.view(0).minimum[20], -40.0);
  history.append(42, &after);
  ASSERT_EQ(history.size(), 22u);
  EXPECT_EQ(history.view(0).time[21], 42.0);
  // An even count: the merged last bin is full (two old bins), so the next sample opens a bin.
  SeriesHistory even(1, 64);
  for (int i = 0; i < 40; ++i) {
    const double v = i;
    even.append(i, &v);
  }
  ASSERT_TRUE(even.compactIfAtLeast(40));
  ASSERT_EQ(even.size(), 20u);
  even.append(40, &next);
  EXPECT_EQ(even.size(), 21u);
}

TEST(SeriesHistory, KeepsEverySampleBelowCapacity) {
  SeriesHistory history(1, 64);
  for (int i = 0; i < 50; ++i) {
    const double v = i * 0.5;
    history.append(i, &v);
  }
  ASSERT_EQ(history.size(), 50u);
  EXPECT_EQ(history.samplesPerBin(), 1u);
  EXPECT_EQ(history.view(0).minimum[17], 8.5);
  EXPECT_EQ(history.view(0).maximum[17], 8.5);
}

TEST(SeriesHistory, CopiesNeverReallocateBeforeCapacity) {
  // The workbench makes its histories by copying a prototype (std::vector::assign); a copy must keep the
  // reservation, or the bins reallocate mid-run (a 10–17 ms frame at 8192 and 16384 samples).
  std::vector<SeriesHistory> histories;
  histories.assign(2, SeriesHistory(3, 4096));
  SeriesHistory assigned;
  assigned = histories[1];
  for (SeriesHistory* history : {&histories[0], &histories[1], &assigned}) {
    const double values[3] = {0.0, 1.0, 2.0};
    history->append(0.0, values);
    const double* time = history->view(0).time;
    const double* maximum = history->view(2).maximum;
    for (int i = 1; i < 4096; ++i) history->append(i, values);
    EXPECT_EQ(history->view(0).time, time);
    EXPECT_EQ(history->view(2).maximum, maximum);
    EXPECT_EQ(history->samplesPerBin(), 1u);
  }
}

// Slider ↔ value mapping of the generated gain sliders.
#include "armlab/widgets/gain_panel.hpp"

TEST(GainSliderMapping, EndsMapToTheSpanAndRoundTripsWithinOneStep) {
  using armlab::widgets::GainPanel;
  using armlab::widgets::SliderSpan;
  const SliderSpan linear{-5.0, 20.0, false}, logarithmic{0.01, 1000.0, true};
  for (const SliderSpan& span : {linear, logarithmic}) {
    EXPECT_DOUBLE_EQ(GainPanel::sliderToValue(span, 0), span.low);
    EXPECT_NEAR(GainPanel::sliderToValue(span, GainPanel::kSliderSteps), span.high, 1e-9 * span.high);
    for (int position : {1, 137, 500, 999}) EXPECT_EQ(GainPanel::valueToSlider(span, GainPanel::sliderToValue(span, position)), position);
    EXPECT_EQ(GainPanel::valueToSlider(span, span.high * 10), GainPanel::kSliderSteps);  // clamped
  }
  // Five decades on a log slider: the middle is the geometric mean, not the arithmetic one.
  EXPECT_NEAR(GainPanel::sliderToValue(logarithmic, GainPanel::kSliderSteps / 2), std::sqrt(0.01 * 1000.0), 1e-9);
  EXPECT_NEAR(GainPanel::sliderToValue(linear, GainPanel::kSliderSteps / 2), 7.5, 1e-12);
}

// Issue 11, item 3: the span is a useful range around the default (it was the whole 0…1e6 with kp = 25 at the far
// left), inside the accepted range; a zero default gets a linear span.
TEST(GainSliderMapping, SpanIsCentredOnTheDefaultWithinTheAcceptedRange) {
  using armlab::widgets::GainPanel;
  armlab::ParameterSpec kp;
  kp.defaultValue = 25.0, kp.minimum = 0.0, kp.maximum = 1e6;
  const auto span = GainPanel::spanAround(kp, kp.defaultValue);
  EXPECT_TRUE(span.logarithmic);
  EXPECT_NEAR(GainPanel::sliderToValue(span, GainPanel::kSliderSteps / 2), 25.0, 1e-9);
  EXPECT_NEAR(span.high / span.low, GainPanel::kSpanFactor * GainPanel::kSpanFactor, 1e-9);
  armlab::ParameterSpec bounded = kp;
  bounded.maximum = 30.0;
  EXPECT_DOUBLE_EQ(GainPanel::spanAround(bounded, 25.0).high, 30.0);
  armlab::ParameterSpec zero;
  zero.defaultValue = 0.0, zero.minimum = 0.0, zero.maximum = 1e6;
  const auto linear = GainPanel::spanAround(zero, 0.0);
  EXPECT_FALSE(linear.logarithmic);
  EXPECT_DOUBLE_EQ(linear.low, 0.0);
  EXPECT_DOUBLE_EQ(linear.high, 1.0);
  armlab::ParameterSpec law;  // weight_law in [0, 1]
  law.minimum = 0.0, law.maximum = 1.0;
  EXPECT_DOUBLE_EQ(GainPanel::spanAround(law, 0.0).high, 1.0);
}
