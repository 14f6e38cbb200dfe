#include "armlab/widgets/metrics_panel.hpp"

#include <QBarCategoryAxis>
#include <QBarSeries>
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QHeaderView>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QLogValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>

namespace armlab::widgets {

namespace {
constexpr double kInitialLogFloor = 1e-3;  ///< rad·s: the IAE axis' floor before any run has data
}  // namespace

MetricsPanel::MetricsPanel(QWidget* parent) : QWidget(parent), table_(new QTableWidget), barView_(new QChartView) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* chart = new QChart;
  chart->setTitle(tr("IAE = ∫|e| dt, eq. (4.102)"));
  QFont titleFont = chart->titleFont();
  titleFont.setPointSize(9);
  titleFont.setBold(true);
  chart->setTitleFont(titleFont);
  chart->setMargins(QMargins(2, 2, 2, 2));
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->legend()->setFont(QFont(font().family(), 8));
  chart->setAnimationOptions(QChart::NoAnimation);
  barView_->setChart(chart);
  barView_->setRenderHint(QPainter::Antialiasing, true);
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
  for (int j = 0; j < dof; ++j) categories_->append(tr("joint %1").arg(j + 1));
  // Logarithmic: compared controllers' IAE often differ by decades (an SMC at 0.008 beside a P-SMC at 20 rad·s
  // under C11), which a linear axis shows as one bar and flat lines.
  barAxis_ = new QLogValueAxis;
  barAxis_->setBase(10.0);
  barAxis_->setTitleText(tr("IAE [rad·s], log scale"));
  barAxis_->setLabelFormat("%g");
  barAxis_->setRange(kInitialLogFloor, 1.0);
  QFont axisFont = barAxis_->labelsFont();
  axisFont.setPointSize(8);
  barAxis_->setLabelsFont(axisFont);
  barAxis_->setTitleFont(axisFont);
  categories_->setLabelsFont(axisFont);
  chart->addAxis(categories_, Qt::AlignBottom);
  chart->addAxis(barAxis_, Qt::AlignLeft);
  bars_->attachAxis(categories_);
  bars_->attachAxis(barAxis_);

  table_->clear();
  table_->setColumnCount(2 + dof);
  QStringList header{tr("controller"), tr("status")};
  for (int j = 0; j < dof; ++j) header << tr("IAE q%1 [rad·s]").arg(j + 1);
  table_->setHorizontalHeaderLabels(header);
  table_->setRowCount(static_cast<int>(labels.size()));
  for (int c = 0; c < labels.size(); ++c) {
    auto* item = new QTableWidgetItem(labels[c]);
    if (c < static_cast<int>(colours.size())) item->setForeground(colours[static_cast<std::size_t>(c)].darker(130));
    table_->setItem(c, 0, item);
    table_->setItem(c, 1, new QTableWidgetItem(tr("running")));
  }
}

void MetricsPanel::setStatus(int controller, const QString& status) {
  if (controller < 0 || controller >= table_->rowCount() || table_->columnCount() < 2) return;
  const QTableWidgetItem* header = table_->horizontalHeaderItem(1);
  if (!header || header->text() != tr("status")) return;  // the final metrics table has no status column
  QTableWidgetItem* item = table_->item(controller, 1);
  if (!item || item->text() != status) table_->setItem(controller, 1, new QTableWidgetItem(status));
}

void MetricsPanel::setLiveIae(const std::vector<std::vector<double>>& iae) {
  double highest = 0.0, lowest = std::numeric_limits<double>::infinity();
  for (const auto& joints : iae)
    for (double v : joints)
      if (std::isfinite(v) && v > 0) highest = std::max(highest, v), lowest = std::min(lowest, v);
  // Whole decades from below the smallest bar to above the largest: the range (and the chart's layout) changes
  // only when a bar crosses a decade, not every frame as the IAE grows.
  if (barAxis_ && highest > 0) {
    const double low = std::pow(10.0, std::floor(std::log10(lowest))), high = std::pow(10.0, std::ceil(std::log10(highest * 1.0001)));
    if (low != barAxis_->min() || high != barAxis_->max()) barAxis_->setRange(low, std::max(high, 10.0 * low));
  }
  // A bar is replaced (each replace re-lays out the series) only when it would move by a pixel or more.
  const double decadesPerPixel =
      barAxis_ ? std::log10(barAxis_->max() / barAxis_->min()) / std::max(1.0, barView_->chart()->plotArea().height()) : 0.0;
  const auto moves = [&](double shown, double v) {
    if (!(shown > 0) || !(v > 0)) return shown != v;
    return !(std::abs(std::log10(v / shown)) < decadesPerPixel);
  };
  const QTableWidgetItem* header = table_->horizontalHeaderItem(1);
  // The table's numbers at a readable 4 Hz: each cell change makes the header re-measure its columns
  // (ResizeToContents), which cost more than the bars themselves at 60 Hz.
  const bool liveTable = header && header->text() == tr("status") &&
                         (!sinceTableUpdate_.isValid() || sinceTableUpdate_.elapsed() >= 250);
  if (liveTable) sinceTableUpdate_.start();
  for (std::size_t c = 0; c < iae.size() && c < barSets_.size(); ++c)
    for (int j = 0; j < dof_ && j < static_cast<int>(iae[c].size()); ++j) {
      const double v = iae[c][static_cast<std::size_t>(j)];
      // Below the axis (0 at the start of a run): drawn as an empty bar at the floor.
      const double shown = barAxis_ ? std::max(v, barAxis_->min()) : v;
      if (std::isfinite(shown) && moves(barSets_[c]->at(j), shown)) barSets_[c]->replace(j, shown);
      if (liveTable && table_->columnCount() > 2 + j) {
        QTableWidgetItem* item = table_->item(static_cast<int>(c), 2 + j);
        if (!item) table_->setItem(static_cast<int>(c), 2 + j, item = new QTableWidgetItem);
        const QString text = QString::number(v, 'g', 4);
        if (item->text() != text) item->setText(text);
      }
    }
}

void MetricsPanel::setFinalMetrics(const std::vector<RunMetrics>& metrics) {
  const auto& descriptors = metricDescriptors();
  QStringList header{tr("controller"), tr("joint")};
  for (const MetricDescriptor& d : descriptors) header << QStringLiteral("%1 [%2]").arg(d.label, d.unit);
  table_->clear();
  table_->setColumnCount(static_cast<int>(header.size()));
  table_->setHorizontalHeaderLabels(header);
  int rows = 0;
  for (const RunMetrics& m : metrics) rows += static_cast<int>(m.joints.size());
  table_->setRowCount(rows);
  int row = 0;
  for (std::size_t c = 0; c < metrics.size(); ++c)
    for (std::size_t j = 0; j < metrics[c].joints.size(); ++j, ++row) {
      table_->setItem(row, 0, new QTableWidgetItem(c < static_cast<std::size_t>(labels_.size()) ? labels_[static_cast<int>(c)] : QString()));
      table_->setItem(row, 1, new QTableWidgetItem(QString::number(j + 1)));
      for (std::size_t d = 0; d < descriptors.size(); ++d)
        table_->setItem(row, 2 + static_cast<int>(d),
                        new QTableWidgetItem(QString::number(metrics[c].joints[j].*(descriptors[d].member), 'g', 5)));
    }
}

QString MetricsPanel::tableCsv() const {
  QString csv;
  for (int c = 0; c < table_->columnCount(); ++c) {
    if (c) csv += ',';
    const QTableWidgetItem* h = table_->horizontalHeaderItem(c);
    csv += '"' + (h ? h->text() : QString()) + '"';
  }
  csv += '\n';
  for (int r = 0; r < table_->rowCount(); ++r) {
    for (int c = 0; c < table_->columnCount(); ++c) {
      if (c) csv += ',';
      const QTableWidgetItem* item = table_->item(r, c);
      csv += '"' + (item ? item->text() : QString()) + '"';
    }
    csv += '\n';
  }
  return csv;
}

}  // namespace armlab::widgets
