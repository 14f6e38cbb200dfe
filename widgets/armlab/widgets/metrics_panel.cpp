#include "armlab/widgets/metrics_panel.hpp"

#include "armlab/scenario/robot_defaults.hpp"

#include <QBarCategoryAxis>
#include <QBarSeries>
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QHeaderView>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QFontMetricsF>
#include <QGraphicsLayout>
#include <QLogValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>

#include "armlab/scenario/robot_defaults.hpp"

namespace armlab::widgets {

namespace {
constexpr double kMaxDecades = 6;         ///< the IAE axis spans at most this many decades
constexpr double kInitialLogFloor = 1e-3;  ///< rad·s: the IAE axis' floor before any run has data

/// Sets a log axis to [low, high] (whole decades) so that both ends get their label. Qt Charts places the labels
/// at the whole powers from ceil(log10(min)) on, and log10(0.001) is -2.9999999999999996 in doubles, so a
/// range from exactly 0.001 had no "0.001" label; a range a hair wider keeps the end decades.
void setDecadeRange(QLogValueAxis* axis, double low, double high) {
  constexpr double kEdge = 1e-9;
  axis->setRange(low * (1.0 - kEdge), high * (1.0 + kEdge));
}
}  // namespace

MetricsPanel::MetricsPanel(QWidget* parent) : QWidget(parent), table_(new QTableWidget), barView_(new QChartView(new QChart)) {
  // The view is built with its chart (QChartView() alone makes a default chart that setChart() would leak).
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  QChart* chart = barView_->chart();
  chart->setTitle(tr("IAE = ∫|e| dt, eq. (4.102)"));
  QFont titleFont = chart->titleFont();
  titleFont.setPointSize(9);
  titleFont.setBold(true);
  chart->setTitleFont(titleFont);
  chart->setMargins(QMargins(2, 2, 2, 2));
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->legend()->setFont(QFont(font().family(), 8));
  // The legend without its frame margins (39 → 21 px), as the time charts (applyChartLook): the bars get the room.
  chart->legend()->setContentsMargins(0, 0, 0, 0);
  if (QGraphicsLayout* entries = chart->legend()->layout()) entries->setContentsMargins(0, 0, 0, 0);
  chart->setAnimationOptions(QChart::NoAnimation);
  // No antialiasing: the bars and grid lines are axis-aligned rectangles, and antialiased repaints of the chart
  // (each time a bar grows by a pixel, a quarter of the frames) cost 0.8 ms median, up to 5 ms (docs/gui-engineering.md).
  barView_->setRenderHint(QPainter::Antialiasing, false);
  barView_->setMinimumHeight(170);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->setVisible(false);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->setMinimumHeight(110);
  QFont small = table_->font();
  small.setPointSize(8);
  table_->setFont(small);
  layout->addWidget(barView_, 3);
  layout->addWidget(table_, 2);
}

void MetricsPanel::setControllers(const QStringList& labels, const std::vector<QColor>& colours, int dof) {
  labels_ = labels;
  dof_ = dof;
  QChart* chart = barView_->chart();
  chart->removeAllSeries();
  for (QAbstractAxis* axis : chart->axes()) {
    chart->removeAxis(axis);
    delete axis;
  }
  barSets_.clear();
  bars_ = new QBarSeries;
  for (int c = 0; c < labels.size(); ++c) {
    auto* set = new QBarSet(labels[c]);
    set->setColor(c < static_cast<int>(colours.size()) ? colours[static_cast<std::size_t>(c)] : QColor(Qt::gray));
    // Empty bars sit at the log axis' floor: a value ≤ 0 has no logarithm (Qt warns at every layout).
    for (int j = 0; j < dof; ++j) set->append(kInitialLogFloor);
    bars_->append(set);
    barSets_.push_back(set);
  }
  chart->addSeries(bars_);
  categories_ = new QBarCategoryAxis;
  // "joint 1" while they fit; "q1" for many joints (six "joint i" labels were elided to "joi…").
  for (int j = 0; j < dof; ++j) categories_->append(dof <= 3 ? tr("joint %1").arg(j + 1) : tr("q%1").arg(j + 1));
  // Logarithmic: compared controllers' IAE often differ by decades (an SMC at 0.008 beside a P-SMC at 20 rad·s
  // under C11), which a linear axis shows as one bar and flat lines.
  barAxis_ = new QLogValueAxis;
  barAxis_->setBase(10.0);
  const bool anyPrismatic = std::find(jointTypes_.begin(), jointTypes_.end(), JointType::prismatic) != jointTypes_.end();
  barAxis_->setTitleText(anyPrismatic ? tr("IAE [rad·s; m·s prismatic], log scale") : tr("IAE [rad·s], log scale"));
  barAxis_->setLabelFormat("%g");
  // Qt elides a label taller than the plot's height over the label count (every decade label was "…" at
  // 1280×720); the decades shown are limited to those whose labels stand clear of each other instead (setLiveIae).
  barAxis_->setTruncateLabels(false);
  decadeLow_ = kInitialLogFloor, decadeHigh_ = 1.0;
  setDecadeRange(barAxis_, decadeLow_, decadeHigh_);
  QFont axisFont = barAxis_->labelsFont();
  axisFont.setPointSize(8);
  barAxis_->setLabelsFont(axisFont);
  barAxis_->setTitleFont(axisFont);
  categories_->setLabelsFont(axisFont);
  chart->addAxis(categories_, Qt::AlignBottom);
  chart->addAxis(barAxis_, Qt::AlignLeft);
  bars_->attachAxis(categories_);
  bars_->attachAxis(barAxis_);

  colours_ = colours;
  table_->clear();
  table_->setWordWrap(true);
  table_->setColumnCount(2 + dof);
  QStringList header{tr("controller"), tr("status")};
  for (int j = 0; j < dof; ++j) header << tr("IAE q%1 [%2]").arg(j + 1).arg(unitOf("rad·s", static_cast<std::size_t>(j)));
  table_->setHorizontalHeaderLabels(header);
  table_->setRowCount(static_cast<int>(labels.size()));
  for (int c = 0; c < labels.size(); ++c) {
    auto* item = new QTableWidgetItem(labels[c]);
    if (c < static_cast<int>(colours.size())) item->setForeground(colours[static_cast<std::size_t>(c)].darker(130));
    table_->setItem(c, 0, item);
    table_->setItem(c, 1, new QTableWidgetItem(tr("diverged")));  // the widest status, for the column's width
  }
  // Sized once for the widest text each column will hold, then fixed: with ResizeToContents every new number
  // re-measured the column (~1 ms per 4 Hz update for four controllers).
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Interactive);
  table_->resizeColumnsToContents();
  const int numberWidth = QFontMetrics(table_->font()).horizontalAdvance(QStringLiteral("8.888e-08")) + 12;
  for (int c = 2; c < table_->columnCount(); ++c) table_->setColumnWidth(c, std::max(table_->columnWidth(c), numberWidth));
  for (int c = 0; c < labels.size(); ++c) table_->setItem(c, 1, new QTableWidgetItem(tr("running")));
}

void MetricsPanel::setStatus(int controller, const QString& status) {
  if (controller < 0 || controller >= table_->rowCount() || table_->columnCount() < 2) return;
  const QTableWidgetItem* header = table_->horizontalHeaderItem(1);
  if (!header || header->text() != tr("status")) return;  // the final metrics table has no status column
  QTableWidgetItem* item = table_->item(controller, 1);
  if (!item || item->text() != status) table_->setItem(controller, 1, new QTableWidgetItem(status));
}

void MetricsPanel::setLiveIae(const std::vector<std::vector<double>>& iae, bool tableMayChange) {
  lastChange_ = {};
  double highest = 0.0, lowest = std::numeric_limits<double>::infinity();
  for (const auto& joints : iae)
    for (double v : joints)
      if (std::isfinite(v) && v > 0) highest = std::max(highest, v), lowest = std::min(lowest, v);
  // Whole decades from below the smallest bar to above the largest: the range (and the chart's layout) changes
  // only when a bar crosses a decade, not every frame as the IAE grows.
  if (barAxis_ && highest > 0) {
    const double high = std::pow(10.0, std::ceil(std::log10(highest * 1.0001)));
    // At most kMaxDecades: CTC on an exact model has an IAE of 1e-13, and 14 decade labels in a short panel were
    // all elided to "…" (a PUMA comparison at 1280×720); bars below the floor are drawn at it (the table has them).
    // Fewer on a short plot: one label per decade, each the font's height plus 2 px apart.
    double decades = kMaxDecades;
    const double plotHeight = barView_->chart()->plotArea().height();
    if (plotHeight > 0) {
      const double labelPitch = QFontMetricsF(barAxis_->labelsFont()).height() + 2.0;
      decades = std::clamp(std::floor(plotHeight / labelPitch) - 1.0, 1.0, kMaxDecades);
    }
    const double low = std::max(std::pow(10.0, std::floor(std::log10(lowest))), high * std::pow(10.0, -decades));
    if (low != decadeLow_ || std::max(high, 10.0 * low) != decadeHigh_) {
      decadeLow_ = low, decadeHigh_ = std::max(high, 10.0 * low);
      setDecadeRange(barAxis_, decadeLow_, decadeHigh_);
      lastChange_.axisChanged = true;
    }
  }
  // A bar is replaced (each replace re-lays out the series) only when it would move by a pixel or more.
  const double decadesPerPixel =
      barAxis_ ? std::log10(barAxis_->max() / barAxis_->min()) / std::max(1.0, barView_->chart()->plotArea().height()) : 0.0;
  const auto moves = [&](double shown, double v) {
    if (!(shown > 0) || !(v > 0)) return shown != v;
    return !(std::abs(std::log10(v / shown)) < decadesPerPixel);
  };
  const QTableWidgetItem* header = table_->horizontalHeaderItem(1);
  // The table's numbers at a readable 4 Hz (at 60 Hz they cost more than the bars themselves). Its columns have
  // fixed widths (setControllers), so a new number does not make the header re-measure every row.
  const bool liveTable = tableMayChange && header && header->text() == tr("status") &&
                         (!sinceTableUpdate_.isValid() || sinceTableUpdate_.elapsed() >= 250);
  if (liveTable) sinceTableUpdate_.start();
  for (std::size_t c = 0; c < iae.size() && c < barSets_.size(); ++c)
    for (int j = 0; j < dof_ && j < static_cast<int>(iae[c].size()); ++j) {
      const double v = iae[c][static_cast<std::size_t>(j)];
      // Below the axis (0 at the start of a run): drawn as an empty bar at the floor.
      const double shown = barAxis_ ? std::max(v, decadeLow_) : v;
      if (std::isfinite(shown) && moves(barSets_[c]->at(j), shown)) {
        barSets_[c]->replace(j, shown);
        ++lastChange_.barsReplaced;
      }
      if (liveTable && table_->columnCount() > 2 + j) {
        QTableWidgetItem* item = table_->item(static_cast<int>(c), 2 + j);
        if (!item) table_->setItem(static_cast<int>(c), 2 + j, item = new QTableWidgetItem);
        const QString text = QString::number(v, 'g', 4);
        if (item->text() != text) {
          item->setText(text);
          lastChange_.tableChanged = true;
        }
      }
    }
}

void MetricsPanel::setFinalMetrics(const std::vector<RunMetrics>& metrics) {
  // One row per metric and joint, one column per controller: ten metrics side by side were three times as wide
  // as the panel (it scrolled sideways); the controllers are few, so their columns share the panel's width.
  const auto& descriptors = metricDescriptors();
  QStringList header{tr("metric")};
  std::size_t joints = 0;
  for (std::size_t c = 0; c < metrics.size(); ++c) {
    header << (c < static_cast<std::size_t>(labels_.size()) ? labels_[static_cast<int>(c)] : QString());
    joints = std::max(joints, metrics[c].joints.size());
  }
  table_->clear();
  table_->setColumnCount(static_cast<int>(header.size()));
  table_->setHorizontalHeaderLabels(header);
  for (int c = 1; c < header.size(); ++c) {
    QTableWidgetItem* item = table_->horizontalHeaderItem(c);
    item->setToolTip(item->text());
    // One word per line: the columns share the panel's width, and Qt 6.4's header cut a long name ("Hybrid
    // CTC-SMC") at both sides instead of eliding it. The header grows to the lines it needs.
    item->setText(item->text().split(QLatin1Char(' '), Qt::SkipEmptyParts).join(QLatin1Char('\n')));
    if (c - 1 < static_cast<int>(colours_.size())) item->setForeground(colours_[static_cast<std::size_t>(c - 1)].darker(130));
  }
  table_->setRowCount(static_cast<int>(descriptors.size() * joints));
  int row = 0;
  for (const MetricDescriptor& d : descriptors)
    for (std::size_t j = 0; j < joints; ++j, ++row) {
      auto* name = new QTableWidgetItem(QStringLiteral("%1 q%2 [%3]").arg(d.label).arg(j + 1).arg(unitOf(d.unit, j)));
      name->setToolTip(name->text());
      table_->setItem(row, 0, name);
      for (std::size_t c = 0; c < metrics.size(); ++c)
        if (j < metrics[c].joints.size()) {
          const double value = metrics[c].joints[j].*(d.member);
          auto* item = new QTableWidgetItem(QString::number(value, 'g', 3));
          item->setToolTip(QString::number(value, 'g', 10));  // every digit on hover (and in the report's metrics.csv)
          table_->setItem(row, 1 + static_cast<int>(c), item);
        }
    }
  // Numbers are elided rather than broken over two lines; the metric names take at most a third of the width (the
  // rest elided, the whole name in the tooltip), the controllers share the remainder (their names one word per line, above).
  table_->setWordWrap(false);
  QHeaderView* columns = table_->horizontalHeader();
  columns->setTextElideMode(Qt::ElideRight);
  columns->setSectionResizeMode(QHeaderView::Stretch);
  columns->setSectionResizeMode(0, QHeaderView::Interactive);
  table_->resizeColumnToContents(0);
  table_->setColumnWidth(0, std::min(table_->columnWidth(0), std::max(80, table_->viewport()->width() / 3)));
}

QString MetricsPanel::unitOf(const char* unit, std::size_t joint) const {
  const JointType type = joint < jointTypes_.size() ? jointTypes_[joint] : JointType::revolute;
  return QString::fromStdString(unitForJoint(unit, type));
}

}  // namespace armlab::widgets
