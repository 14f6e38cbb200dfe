// Readable axis ticks that cannot run away (docs/gui-engineering.md, "Tick steps"): the step that
// TimeSeriesChart::readableTickStep gives leaves at most kMaxTicks ticks for any range, counted the way Qt Charts 6.4
// draws a dynamic axis (ChartValueAxisY::calculateLayout and ChartAxisElement::createValueLabels: from the first
// multiple of the step at or after the minimum, add the step while the value is <= the maximum), and a range change
// never meets the step of the range before (the Tune tab's convergence plot made 4e8 ticks and grew past 4 GB).
#include <gtest/gtest.h>

#include <QChart>
#include <QChartView>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QTest>
#include <QValueAxis>
#include <cmath>
#include <limits>
#include <vector>

#include "armlab/tune/optimiser.hpp"
#include "armlab/widgets/phase_plot_chart.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "gui_test_support.hpp"
#include "main_window.hpp"
#include "tune_tab.hpp"

using armlab::widgets::TimeSeriesChart;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kLargest = std::numeric_limits<double>::max();
constexpr double kSmallest = std::numeric_limits<double>::min();

/// The ticks Qt Charts 6.4 draws on [min, max] with a dynamic step anchored at 0, its own loop; stops counting at
/// `cap` (the loop Qt runs would go on: an unbounded count shows as cap + 1).
long qtTickCount(double min, double max, double step, long cap = 1000) {
  const double anchor = 0.0;
  const double ticksFromAnchor = (anchor - min) / step;
  double value = anchor - std::floor(ticksFromAnchor) * step;
  long count = 0;
  while (value <= max) {
    if (++count > cap) break;
    value += step;
  }
  return count;
}

bool isOneTwoFive(double step) {
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  return std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 || std::abs(mantissa - 5) < 1e-6;
}

struct Range {
  double min, max;
};

/// Qt lays a shown axis out inside setRange (and inside attachAxis, which sets the range from the series' domain)
/// with the step the axis has at that moment (QValueAxisPrivate::setRange: minChanged, maxChanged, then the layout,
/// then rangeChanged). This guard counts the ticks that layout meets, for the range it lays out and the step then in
/// place, and replaces a step that would draw more than kMaxTicks by a sane one, so that a regression fails the test
/// instead of hanging it (the Tune tab's plot grew past 4 GB in CI). Between minChanged and maxChanged the range is
/// half changed (the new minimum, the old maximum): the axis has fixed ticks there, which nothing lays out, and its
/// dynamic ones back before the layout (at maxChanged, or at rangeChanged when the maximum stayed).
class LayoutGuard {
 public:
  explicit LayoutGuard(QValueAxis* axis) : axis_(axis) {
    connections_[0] = QObject::connect(axis, &QValueAxis::minChanged, [this] {
      if (axis_->tickType() != QValueAxis::TicksDynamic) return;
      halfChanged_ = true;
      axis_->setTickType(QValueAxis::TicksFixed);
    });
    connections_[1] = QObject::connect(axis, &QValueAxis::maxChanged, [this](double max) { settle(axis_->min(), max); });
    // After a layout with fixed ticks (only the minimum changed): what the dynamic ones would have met.
    connections_[2] = QObject::connect(axis, &QValueAxis::rangeChanged, [this](double min, double max) { settle(min, max); });
  }
  ~LayoutGuard() {
    for (const QMetaObject::Connection& c : connections_) QObject::disconnect(c);
  }
  LayoutGuard(const LayoutGuard&) = delete;
  LayoutGuard& operator=(const LayoutGuard&) = delete;
  /// The most ticks a layout met since the last reset.
  long worst() const { return worst_; }
  void reset() { worst_ = 0; }

 private:
  void settle(double min, double max) {
    if (halfChanged_) {
      halfChanged_ = false;
      axis_->setTickType(QValueAxis::TicksDynamic);
    }
    if (axis_->tickType() != QValueAxis::TicksDynamic || !(max >= min)) return;
    const long count = qtTickCount(min, max, axis_->tickInterval(), 100000);
    worst_ = std::max(worst_, count);
    if (count > TimeSeriesChart::kMaxTicks) axis_->setTickInterval(std::max(max - min, std::max(std::abs(min), std::abs(max))));
  }
  QValueAxis* axis_;
  bool halfChanged_ = false;
  long worst_ = 0;
  QMetaObject::Connection connections_[3];
};

/// Ranges a plot can meet: ordinary ones, the two of the CI hang, one value, 24 decades, a span far below the
/// doubles' resolution at its magnitude, the ends of the doubles, subnormals, crossed, NaN and infinite ends.
const std::vector<Range>& ranges() {
  static const std::vector<Range> all{
      {0, 1},          {0, 2},           {0.02, 1.32},    {-3.3e-3, 2.1e-3},  {99990, 100010},  {-250, 310},
      {1.1599922371942437e-11, 6.0154626336491013e-11}, {1.9914237186558867, 1.9954105529274699},
      {2, 2},          {0, 0},           {-1, -1},        {1e-12, 1e12},      {0, 1e12},        {-1e12, -1e-12},
      {1e12, 1e12 + 1e-4},               {1e15, 1e15 + 1}, {1e300, 1e300},    {-1e300, 1e300},  {-kLargest, kLargest},
      {kLargest / 2, kLargest},          {0, kLargest},    {kSmallest, 2 * kSmallest},          {0, 5e-324},
      {1e-300, 1e-299},                  {5, 3},           {kNaN, 1},         {0, kNaN},        {kNaN, kNaN},
      {0, kInf},       {-kInf, kInf},    {-kInf, 0},       {kInf, kInf}};
  return all;
}

}  // namespace

TEST(AxisTicks, EveryRangeGetsAPositiveOneTwoFiveStepWithAtMostTwelveTicks) {
  armlab::test::application();
  QFont font;
  font.setPointSize(8);
  long calls = 0;
  for (const Range& r : ranges())
    for (int ticks : {-5, 0, 1, 4, 5, 6, 12, 50, 100000})
      for (double pixels : {kNaN, -1.0, 0.0, 3.0, 104.0, 461.0, kInf})
        for (Qt::Orientation orientation : {Qt::Horizontal, Qt::Vertical})
          for (double minimumStep : {0.0, 1.0, -1.0, kNaN}) {
            ++calls;
            const double step = TimeSeriesChart::readableTickStep(r.min, r.max, ticks, pixels, orientation, font, minimumStep);
            const std::string where = "[" + std::to_string(r.min) + ", " + std::to_string(r.max) + "] ticks " +
                                      std::to_string(ticks) + " pixels " + std::to_string(pixels) + " minimum step " +
                                      std::to_string(minimumStep);
            ASSERT_TRUE(std::isfinite(step) && step > 0) << step << " for " << where;
            EXPECT_TRUE(isOneTwoFive(step)) << step << " for " << where;
            if (minimumStep == 1.0) {
              EXPECT_GE(step, 1.0) << where;
            }
            // A crossed or non-finite range is refused by QValueAxis::setRange: no ticks to count.
            if (!(r.min <= r.max) || !std::isfinite(r.min) || !std::isfinite(r.max)) continue;
            const long count = qtTickCount(r.min, r.max, step);
            ASSERT_LE(count, TimeSeriesChart::kMaxTicks) << "step " << step << " for " << where;
            // A range well above the doubles' resolution keeps a scale when asked for one (4 … 12 intervals): two
            // ticks at least (a minimum step wider than half the range aside).
            const double magnitude = std::max(std::abs(r.min), std::abs(r.max));
            const bool scale = ticks >= 4 && ticks <= 12 && !(minimumStep == 1.0 && r.max - r.min < 2);
            if (scale && r.max - r.min > 1e-6 * magnitude && r.max - r.min > 1e-300) {
              EXPECT_GE(count, 2) << "step " << step << " for " << where;
            }
          }
  EXPECT_GT(calls, 10000);
}

// The same steps as before for the charts' usual ranges and tick counts: the bound changes only what ran away.
TEST(AxisTicks, OrdinaryRangesKeepTheirNiceStep) {
  armlab::test::application();
  const QFont font;
  for (const Range& r : std::vector<Range>{{0, 10}, {0.02, 1.32}, {-250, 310}, {1e-7, 4.2e-7}, {99990, 100010}})
    for (int ticks : {4, 5, 6})
      EXPECT_EQ(TimeSeriesChart::readableTickStep(r.min, r.max, ticks, 0.0, Qt::Vertical, font),
                TimeSeriesChart::niceTickStep(r.max - r.min, ticks))
          << "[" << r.min << ", " << r.max << "] " << ticks;
}

TEST(AxisTicks, LogAxisLabelsWholeDecadesAtMostTwelveOfThem) {
  armlab::test::application();
  QFont font;
  font.setPointSize(8);
  const std::vector<Range> logRanges{{0.195, 12.3}, {1e-12 / 1.5, 1.5e12}, {6.7e-13, 1.5e-12}, {1, 1},
                                     {kSmallest, kLargest}, {5e-324, 1}, {1e-300, 1e300}, {2, 1e6}};
  for (const Range& r : logRanges)
    for (double pixels : {0.0, 60.0, 104.0, 400.0}) {
      const double decades = TimeSeriesChart::readableLogDecades(r.min, r.max, pixels, font);
      ASSERT_TRUE(decades >= 1 && decades == std::floor(decades) && isOneTwoFive(decades))
          << decades << " for [" << r.min << ", " << r.max << "] at " << pixels << " px";
      // QLogValueAxis labels the powers of its base 10^decades within the range.
      const long labels = qtTickCount(std::log10(r.min), std::log10(r.max), decades);
      EXPECT_LE(labels, TimeSeriesChart::kMaxTicks) << "[" << r.min << ", " << r.max << "] at " << pixels << " px";
      if (pixels >= 104.0 && std::log10(r.max / r.min) >= 2) {
        EXPECT_GE(labels, 2) << "[" << r.min << ", " << r.max << "] at " << pixels << " px";
      }
    }
  // 24 decades on a plot 104 px high (the Tune tab at 1280×720): a label every 5 decades, not 25 labels.
  EXPECT_EQ(TimeSeriesChart::readableLogDecades(1e-12 / 1.5, 1.5e12, 104.0, font), 5.0);
  EXPECT_EQ(TimeSeriesChart::readableLogDecades(0.195, 12.3, 104.0, font), 1.0);
  for (double bad : {0.0, -1.0, kNaN}) EXPECT_EQ(TimeSeriesChart::readableLogDecades(bad, 10, 104.0, font), 1.0);
}

// The CI hang, without the hang: a shown chart's axis gets the costs of the window target's tuning (near 1e-11,
// step 1e-11), then those of the IK tuning (near 2), then others; the layout inside each setRange must meet the new
// range's step (LayoutGuard).
TEST(AxisTicks, ARangeChangeIsLaidOutWithTheStepOfTheNewRange) {
  armlab::test::application();
  QChartView view(new QChart);
  auto* series = new QLineSeries;
  series->append({{0, 0}, {1, 1}});
  view.chart()->addSeries(series);
  auto* horizontal = new QValueAxis;
  auto* vertical = new QValueAxis;
  view.chart()->addAxis(horizontal, Qt::AlignBottom);
  view.chart()->addAxis(vertical, Qt::AlignLeft);
  series->attachAxis(horizontal);
  series->attachAxis(vertical);
  view.resize(500, 200);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  const double height = view.chart()->plotArea().height();
  ASSERT_GT(height, 50);
  const Range costs[] = {{1.1599922371942437e-11, 6.0154626336491013e-11}, {1.9914237186558867, 1.9954105529274699},
                         {1e-12, 1e12}, {0.999e-12, 1.001e-12}, {0, 10}, {1e12, 1e12 + 1e-4}};
  LayoutGuard guard(vertical);
  for (int pass = 0; pass < 2; ++pass)
    for (const Range& r : costs) {
      guard.reset();
      TimeSeriesChart::setRangeWithReadableTicks(vertical, r.min, r.max, TimeSeriesChart::kValueTicks, height);
      // Qt 6.4 takes the ends as asked (Qt 5 compared them fuzzily and could keep an old end, which the step
      // computed for the new range would then meet).
      EXPECT_EQ(vertical->min(), r.min);
      EXPECT_EQ(vertical->max(), r.max);
      EXPECT_LE(guard.worst(), TimeSeriesChart::kMaxTicks) << "[" << r.min << ", " << r.max << "] laid out with the old step";
      EXPECT_LE(qtTickCount(r.min, r.max, vertical->tickInterval()), TimeSeriesChart::kMaxTicks);
      EXPECT_EQ(vertical->tickType(), QValueAxis::TicksDynamic);
      QCoreApplication::processEvents();
    }
  // A non-finite or crossed range leaves the axis, its step included, as it was.
  const double min = vertical->min(), max = vertical->max(), step = vertical->tickInterval();
  for (const Range& r : std::vector<Range>{{kNaN, 1}, {0, kInf}, {5, 3}}) {
    TimeSeriesChart::setRangeWithReadableTicks(vertical, r.min, r.max, TimeSeriesChart::kValueTicks, height);
    EXPECT_EQ(vertical->min(), min);
    EXPECT_EQ(vertical->max(), max);
    EXPECT_EQ(vertical->tickInterval(), step);
  }
}

// The phase plot refits both axes to its curves: a CTC run's errors near 1e-10, then a PID run's near 1 (a range
// 1e9 times wider), and back.
TEST(AxisTicks, PhasePlotRefitsAreLaidOutWithTheStepOfTheNewRange) {
  armlab::test::application();
  armlab::widgets::PhasePlotChart plot;
  plot.setCurves({{"a", Qt::blue}});
  plot.resize(400, 300);
  plot.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&plot));
  LayoutGuard errorGuard(plot.errorAxis()), rateGuard(plot.rateAxis());
  for (int pass = 0; pass < 2; ++pass)
    for (double scale : {1e-10, 1.0, 1e-10, 0.0, 3e5}) {
      errorGuard.reset();
      rateGuard.reset();
      plot.setPoints(0, {{-scale, 2 * scale}, {scale, -3 * scale}, {0.5 * scale, 0}});
      plot.fitAxes();
      QCoreApplication::processEvents();
      EXPECT_LE(errorGuard.worst(), TimeSeriesChart::kMaxTicks) << scale;
      EXPECT_LE(rateGuard.worst(), TimeSeriesChart::kMaxTicks) << scale;
      for (const QValueAxis* axis : {plot.errorAxis(), plot.rateAxis()}) {
        const long ticks = qtTickCount(axis->min(), axis->max(), axis->tickInterval());
        EXPECT_GE(ticks, 2) << scale;
        EXPECT_LE(ticks, TimeSeriesChart::kMaxTicks) << scale;
      }
    }
}

// The Tune tab's convergence plot for every cost it can meet: no evaluation yet (the empty plot), one, all equal,
// zeros, NaN and infinity among them, 24 decades, the ends of the doubles, and the sequence that hung CI (the window
// target's costs near 1e-11, then the IK target's near 2), twice over so that each case also follows every other.
// Each axis ticks at 1-2-5 steps (whole evaluations), at most kMaxTicks of them and a scale of two at least; the log
// axis labels every 1, 2, 5 … decades; the visible cost axis holds every finite cost drawn.
TEST(AxisTicks, TuneTabConvergencePlotIsReadableAndBoundedForAnyCosts) {
  auto window = armlab::test::makeWindow();
  window->resize(1280, 720);
  window->show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(window.get()));
  window->showTab(4);
  armlab::gui::TuneTab* tab = window->tuneTab();
  ASSERT_NE(tab, nullptr);
  QCoreApplication::processEvents();
  const std::vector<std::vector<double>> cases{
      {},
      {1.9934171357916783},
      {2, 2, 2, 2},
      {0, 0},
      {kNaN},
      {1, kNaN, kInf, 2, -kInf},
      {1e-12, 1, 1e12},
      {1.4948522645359581e-11, 5.6806026063073875e-11, 3e-11},
      {2.626, 1.917, 2.1, 1.95},
      {1e300, 1e-300},
      {kLargest, 1},
      {kLargest, kLargest / 2}};
  LayoutGuard evaluationGuard(tab->evaluationAxis()), costGuard(tab->linearCostAxis());
  for (int pass = 0; pass < 2; ++pass)
    for (const std::vector<double>& costs : cases) {
      evaluationGuard.reset();
      costGuard.reset();
      std::vector<armlab::tune::Evaluation> evaluations;
      for (std::size_t i = 0; i < costs.size(); ++i) evaluations.push_back({static_cast<int>(i) + 1, {}, costs[i]});
      tab->replot(evaluations);
      QCoreApplication::processEvents();
      std::string what = "costs";
      for (double c : costs) what += " " + std::to_string(c);
      EXPECT_LE(evaluationGuard.worst(), TimeSeriesChart::kMaxTicks) << what << ": laid out with an old step";
      EXPECT_LE(costGuard.worst(), TimeSeriesChart::kMaxTicks) << what << ": laid out with an old step";
      const QValueAxis* evaluation = tab->evaluationAxis();
      EXPECT_EQ(evaluation->tickType(), QValueAxis::TicksDynamic) << what;
      const double every = evaluation->tickInterval();
      EXPECT_TRUE(every >= 1 && every == std::floor(every) && isOneTwoFive(every)) << every << " for " << what;
      const long evaluationTicks = qtTickCount(evaluation->min(), evaluation->max(), every);
      EXPECT_GE(evaluationTicks, 2) << what;
      EXPECT_LE(evaluationTicks, TimeSeriesChart::kMaxTicks) << what;
      EXPECT_GE(evaluation->max(), static_cast<double>(costs.size())) << what;
      double low = kInf, high = -kInf;
      for (double c : costs)
        if (std::isfinite(c)) low = std::min(low, std::max(c, 1e-12)), high = std::max(high, std::max(c, 1e-12));
      const QValueAxis* linear = tab->linearCostAxis();
      const QLogValueAxis* log = tab->logCostAxis();
      ASSERT_NE(linear->isVisible(), log->isVisible()) << what;
      if (linear->isVisible()) {
        EXPECT_EQ(linear->tickType(), QValueAxis::TicksDynamic) << what;
        EXPECT_TRUE(isOneTwoFive(linear->tickInterval())) << linear->tickInterval() << " for " << what;
        const long ticks = qtTickCount(linear->min(), linear->max(), linear->tickInterval());
        EXPECT_GE(ticks, 2) << what;
        EXPECT_LE(ticks, TimeSeriesChart::kMaxTicks) << what;
        if (high >= low) {
          EXPECT_TRUE(linear->min() <= low && linear->max() >= high) << what;
        }
      } else {
        const double decades = std::log10(log->base());
        EXPECT_NEAR(decades, std::round(decades), 1e-9) << log->base() << " for " << what;
        const long labels = qtTickCount(std::log10(log->min()), std::log10(log->max()), std::round(decades));
        EXPECT_GE(labels, 1) << what;
        EXPECT_LE(labels, TimeSeriesChart::kMaxTicks) << what;
        if (high >= low) {
          EXPECT_TRUE(log->min() <= low && log->max() >= high) << what;
        }
      }
    }
}
