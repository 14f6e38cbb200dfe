#include "robustness_tab.hpp"

#include <QBarCategoryAxis>
#include <QBarSeries>
#include <QBarSet>
#include <QBoxPlotSeries>
#include <QBoxSet>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QCoreApplication>
#include <QDir>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QScatterSeries>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "armlab/sweep/statistics.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "armlab/sweep/sweep_presets.hpp"
#include "armlab/sweep/sweep_runner.hpp"
#include "armlab/widgets/compact_combo.hpp"
#include "factor_table.hpp"

namespace armlab::gui {

namespace {

QChartView* makeChartView() {
  auto* view = new QChartView(new QChart);
  view->setRenderHint(QPainter::Antialiasing);
  view->setMinimumHeight(220);
  return view;
}

void resetChart(QChart* chart, const QString& title) {
  chart->removeAllSeries();  // deletes the series
  // removeAxis hands the axis back to the caller (issue 18's audit): without the delete every redraw (a metric or
  // factor picked, a sweep finished) leaked two axes per chart.
  for (auto* axis : chart->axes()) {
    chart->removeAxis(axis);
    delete axis;
  }
  chart->setTitle(title);
  chart->legend()->setAlignment(Qt::AlignBottom);
}

QTableWidgetItem* item(const QString& text) { return new QTableWidgetItem(text); }

/// A factor's key path as an axis names it: without its first part when it has several ("perturbations.mass_percent"
/// is "mass_percent", "perturbations.noise.position" is "noise.position"), so the title fits a narrow chart.
QString shortFactorName(const QString& path) {
  const int dot = path.indexOf('.');
  return dot > 0 && dot + 1 < path.size() ? path.mid(dot + 1) : path;
}

/// 1-2-5 ticks on `chart`'s value axes that fit its plot: Qt Charts elides a tick label wider than the plot's width
/// over the tick count (the scatter's factor axis, four fixed "%.3g" ticks, came out cut at 1280×720).
void applyReadableTicks(QChart* chart) {
  const QRectF plot = chart->plotArea();
  for (QAbstractAxis* axis : chart->axes())
    if (auto* values = qobject_cast<QValueAxis*>(axis)) {
      values->setTruncateLabels(false);  // the ticks are spaced for their labels instead (readableTickStep)
      widgets::TimeSeriesChart::applyReadableTicks(values, 4, values->orientation() == Qt::Horizontal ? plot.width() : plot.height());
    }
}

}  // namespace

RobustnessTab::RobustnessTab(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* bar = new QHBoxLayout;
  bar->addWidget(new QLabel(tr("Sweep")));
  sweepChoice_ = new QComboBox;
  sweepChoice_->setObjectName("robustnessSweep");
  sweepChoice_->addItem(tr("Current scenario, factors below"));
  for (const auto& name : sweep::sweepPresetNames()) sweepChoice_->addItem(QString::fromStdString(name));
  // Sized to a few words, not to the longest preset name, so that the tab fits the middle column at 1280 px.
  widgets::sizeToAFewWords(sweepChoice_, 140);
  bar->addWidget(sweepChoice_, 1);
  bar->addWidget(new QLabel(tr("Draws")));
  draws_ = new QSpinBox;
  draws_->setObjectName("robustnessDraws");
  draws_->setRange(1, 1000000);
  draws_->setValue(1000);
  bar->addWidget(draws_);
  bar->addWidget(new QLabel(tr("Threads")));
  threads_ = new QSpinBox;
  threads_->setRange(1, 256);
  threads_->setValue(std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  bar->addWidget(threads_);
  runButton_ = new QPushButton(tr("Run sweep"));
  runButton_->setObjectName("robustnessRun");
  stopButton_ = new QPushButton(tr("Stop"));
  stopButton_->setEnabled(false);
  bar->addStretch(1);
  layout->addLayout(bar);

  factorTable_ = makeFactorTable("robustnessFactors");  // the Tune tab's robust factors too (factor_table.hpp)
  factorTable_->setMaximumHeight(130);
  layout->addWidget(factorTable_);

  auto* choices = new QHBoxLayout;
  choices->addWidget(new QLabel(tr("Metric")));
  metricChoice_ = new QComboBox;
  metricChoice_->setObjectName("robustnessMetric");
  widgets::sizeToAFewWords(metricChoice_, 110);
  choices->addWidget(metricChoice_, 1);
  choices->addWidget(new QLabel(tr("Scatter against factor")));
  factorChoice_ = new QComboBox;
  widgets::sizeToAFewWords(factorChoice_, 110);
  choices->addWidget(factorChoice_, 1);
  layout->addLayout(choices);
  // Run, Stop, the progress and the status on a row of their own: beside the sweep's settings and the two pickers
  // they made the tab 650 px wide, wider than the middle column of a 1280-pixel window.
  auto* progressRow = new QHBoxLayout;
  progressRow->addWidget(runButton_);
  progressRow->addWidget(stopButton_);
  progress_ = new QProgressBar;
  progress_->setFormat(tr("%v / %m draws"));
  progressRow->addWidget(progress_, 1);
  status_ = new QLabel(tr("A sweep runs every controller of the scenario on the same seeded draws (docs/sweeps.md)."));
  status_->setWordWrap(true);
  progressRow->addWidget(status_, 2);
  layout->addLayout(progressRow);

  auto* charts = new QSplitter(Qt::Horizontal);
  boxView_ = makeChartView();
  histogramView_ = makeChartView();
  scatterView_ = makeChartView();
  scatterView_->setObjectName("robustnessScatter");
  // Ticks follow the plot's size (a narrow window, the splitter moved) so that no label is elided.
  for (QChartView* view : {boxView_, scatterView_})
    connect(view->chart(), &QChart::plotAreaChanged, this, [chart = view->chart()] { applyReadableTicks(chart); });
  for (QChartView* view : {boxView_, histogramView_, scatterView_}) view->setMinimumWidth(150);
  charts->addWidget(boxView_);
  charts->addWidget(histogramView_);
  charts->addWidget(scatterView_);
  layout->addWidget(charts, 3);

  pairsTable_ = new QTableWidget(0, 6);
  pairsTable_->setObjectName("robustnessPairs");
  pairsTable_->setHorizontalHeaderLabels(
      {tr("a"), tr("b"), tr("draws"), tr("mean a − b"), tr("bootstrap 95 % CI"), tr("Wilcoxon p")});
  pairsTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  pairsTable_->verticalHeader()->setVisible(false);
  pairsTable_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  layout->addWidget(pairsTable_, 1);

  pollTimer_ = new QTimer(this);
  pollTimer_->setInterval(100);
  connect(pollTimer_, &QTimer::timeout, this, &RobustnessTab::poll);
  connect(runButton_, &QPushButton::clicked, this, [this] { run(); });
  connect(stopButton_, &QPushButton::clicked, this, [this] { stop(); });
  connect(sweepChoice_, &QComboBox::currentIndexChanged, this, &RobustnessTab::selectSweep);
  connect(metricChoice_, &QComboBox::currentIndexChanged, this, [this] { showResults(); });
  connect(factorChoice_, &QComboBox::currentIndexChanged, this, [this] { showResults(); });
  selectSweep(0);
}

RobustnessTab::~RobustnessTab() {
  stopRequested_ = true;
  if (worker_.joinable()) worker_.join();
  std::error_code ignored;
  if (!folder_.empty()) std::filesystem::remove_all(folder_, ignored);
}

void RobustnessTab::selectSweep(int index) {
  if (sweepChoice_->currentIndex() != index) sweepChoice_->setCurrentIndex(index);
  factorTable_->setRowCount(0);
  if (index <= 0) {
    // Defaults for the current scenario: the §4.6 ranges (masses ±20 %, noise amplitude, its seed).
    const QStringList rows[] = {{"perturbations.mass_percent", "uniform", "-20", "20", "no"},
                                {"perturbations.noise.position", "uniform", "0", "0.03", "no"},
                                {"seed", "uniform", "1", "2000000000", "yes"}};
    for (const auto& row : rows) appendFactorRow(factorTable_, row);
    factorTable_->setEditTriggers(QAbstractItemView::AllEditTriggers);
    return;
  }
  const sweep::SweepSpec spec = sweep::loadSweepPreset(sweepChoice_->itemText(index).toStdString());
  fillFactorTable(spec);
  draws_->setValue(static_cast<int>(std::min<std::uint64_t>(spec.drawCount(), 1000000)));
  factorTable_->setEditTriggers(QAbstractItemView::NoEditTriggers);
}

void RobustnessTab::fillFactorTable(const sweep::SweepSpec& spec) {
  for (const auto& factor : spec.factors)
    appendFactorRow(factorTable_, {QString::fromStdString(factor.path), QString::fromStdString(factor.distribution.describe()),
                                   QString::number(factor.distribution.minimum), QString::number(factor.distribution.maximum),
                                   factor.integer ? "yes" : "no"});
}

std::string RobustnessTab::specJson() const {
  nlohmann::json spec;
  if (sweepChoice_->currentIndex() > 0) {
    spec = nlohmann::json::parse(sweep::sweepPresetText(sweepChoice_->currentText().toStdString()));
  } else {
    spec["name"] = "workbench: " + scenario_.name;
    spec["base"] = {{"scenario", nlohmann::json::parse(serializeScenario(scenario_))}};
    spec["seed"] = 1;
    spec["design"] = {{"kind", "monte_carlo"}, {"latin_hypercube", true}};
    spec["factors"] = factorsJson(factorTable_);
  }
  if (spec["design"].value("kind", std::string("monte_carlo")) == "monte_carlo") spec["design"]["samples"] = draws_->value();
  return spec.dump();
}

bool RobustnessTab::run() {
  if (busy()) return false;
  try {
    spec_ = sweep::parseSweepSpec(specJson());
  } catch (const std::exception& error) {
    emit failed(QString::fromStdString(error.what()));
    status_->setText(QString::fromStdString(error.what()));
    return false;
  }
  if (worker_.joinable()) worker_.join();
  static int counter = 0;
  std::error_code ignored;
  if (!folder_.empty()) std::filesystem::remove_all(folder_, ignored);
  folder_ = QDir::temp()
                .filePath(QString("armlab-robustness-%1-%2").arg(QCoreApplication::applicationPid()).arg(++counter))
                .toStdString();
  std::filesystem::remove_all(folder_, ignored);
  drawsTotal_ = spec_->drawCount();
  drawsDone_ = 0;
  stopRequested_ = false;
  finished_ = false;
  complete_ = false;
  workerError_.clear();
  progress_->setRange(0, static_cast<int>(std::min<std::uint64_t>(drawsTotal_, 1u << 30)));
  progress_->setValue(0);
  runButton_->setEnabled(false);
  stopButton_->setEnabled(true);
  status_->setText(tr("Running %1 draws × %2 controllers…").arg(drawsTotal_).arg(spec_->controllerCount()));
  // The engine of armlab-cli sweep, on its own threads (oneTBB); the GUI polls the count.
  worker_ = std::thread([this, spec = *spec_, folder = folder_, threads = threads_->value()] {
    try {
      sweep::prepareFolder(spec, folder);
      sweep::ShardOptions options;
      options.threads = threads;
      options.stop = &stopRequested_;
      options.progress = [this](std::uint64_t done, std::uint64_t) { drawsDone_ = done; };
      const sweep::ShardResult result = sweep::runShard(spec, folder, options);
      if (result.complete) sweep::finishSweep(spec, folder, 1);
      complete_ = result.complete;
    } catch (const std::exception& error) {
      workerError_ = error.what();
    }
    finished_ = true;
  });
  pollTimer_->start();
  return true;
}

void RobustnessTab::poll() {
  progress_->setValue(static_cast<int>(drawsDone_.load()));
  if (!finished_) return;
  pollTimer_->stop();
  worker_.join();
  runButton_->setEnabled(true);
  stopButton_->setEnabled(false);
  if (!workerError_.empty()) {
    status_->setText(QString::fromStdString(workerError_));
    emit failed(QString::fromStdString(workerError_));
    return;
  }
  if (!complete_) {
    status_->setText(tr("Stopped after %1 of %2 draws.").arg(drawsDone_.load()).arg(drawsTotal_));
    return;
  }
  loadResults();
  showResults();
  emit finished();
}

void RobustnessTab::loadResults() {
  rows_.clear();
  pairs_.clear();
  labels_.assign(static_cast<std::size_t>(spec_->controllerCount()), "");
  std::ifstream rows(std::filesystem::path(folder_) / "rows.csv");
  std::string line;
  std::getline(rows, line);
  columns_ = sweep::splitCsvRecord(line);
  columns_.erase(columns_.begin() + 2);  // label
  const auto status = static_cast<std::size_t>(
      std::find(columns_.begin(), columns_.end(), "status") - columns_.begin());
  while (std::getline(rows, line)) {
    std::vector<std::string> fields = sweep::splitCsvRecord(line);
    Row row;
    row.draw = std::stoull(fields[0]);
    row.controller = std::stoi(fields[1]);
    labels_[static_cast<std::size_t>(row.controller)] = fields[2];
    fields.erase(fields.begin() + 2);
    row.ok = fields[status] == "ok";
    for (const auto& f : fields) row.values.push_back(std::strtod(f.c_str(), nullptr));
    rows_.push_back(std::move(row));
  }
  std::ifstream pairs(std::filesystem::path(folder_) / "pairs.csv");
  std::getline(pairs, line);
  while (std::getline(pairs, line)) pairs_.push_back(sweep::splitCsvRecord(line));

  const QString metric = metricChoice_->currentText(), factor = factorChoice_->currentText();
  metricChoice_->blockSignals(true);
  factorChoice_->blockSignals(true);
  metricChoice_->clear();
  factorChoice_->clear();
  const auto firstMetric = status + 3;
  for (std::size_t c = firstMetric; c < columns_.size(); ++c) metricChoice_->addItem(QString::fromStdString(columns_[c]));
  for (const auto& f : spec_->factors) factorChoice_->addItem(QString::fromStdString(f.path));
  metricChoice_->setCurrentIndex(std::max(0, metricChoice_->findText(metric)));
  factorChoice_->setCurrentIndex(std::max(0, factorChoice_->findText(factor)));
  metricChoice_->blockSignals(false);
  factorChoice_->blockSignals(false);

  QString summary = tr("%1 draws:").arg(rows_.size() / labels_.size());
  for (std::size_t c = 0; c < labels_.size(); ++c) {
    std::size_t diverged = 0;
    for (const auto& row : rows_) diverged += row.controller == static_cast<int>(c) && !row.ok;
    summary += tr(" %1 %2 not finished;").arg(QString::fromStdString(labels_[c])).arg(diverged);
  }
  status_->setText(summary + tr(" click a point of the scatter to open that draw."));
}

void RobustnessTab::showResults() {
  if (rows_.empty() || metricChoice_->count() == 0) return;
  const std::string metric = metricChoice_->currentText().toStdString();
  const auto metricColumn = static_cast<std::size_t>(std::find(columns_.begin(), columns_.end(), metric) - columns_.begin());
  const auto factorColumn = static_cast<std::size_t>(
      std::find(columns_.begin(), columns_.end(), factorChoice_->currentText().toStdString()) - columns_.begin());
  const std::size_t controllers = labels_.size();
  std::vector<std::vector<double>> values(controllers);
  for (const auto& row : rows_)
    if (row.ok && std::isfinite(row.values[metricColumn]))
      values[static_cast<std::size_t>(row.controller)].push_back(row.values[metricColumn]);
  const QString metricTitle = QString::fromStdString(metric);

  // Box plot: whiskers at 5 and 95 %, box at the quartiles (docs/sweeps.md).
  QChart* box = boxView_->chart();
  resetChart(box, tr("%1: 5–95 %, quartiles, median").arg(metricTitle));
  auto* boxes = new QBoxPlotSeries;
  double low = INFINITY, high = -INFINITY;
  for (std::size_t c = 0; c < controllers; ++c) {
    std::vector<double> sorted = values[c];
    std::sort(sorted.begin(), sorted.end());
    if (sorted.empty()) continue;
    using sweep::quantileOfSorted;
    auto* set = new QBoxSet(quantileOfSorted(sorted, 0.05), quantileOfSorted(sorted, 0.25),
                            quantileOfSorted(sorted, 0.5), quantileOfSorted(sorted, 0.75),
                            quantileOfSorted(sorted, 0.95), QString::fromStdString(labels_[c]));
    if (!colours_.empty()) set->setBrush(colours_[c % colours_.size()]);
    boxes->append(set);
    low = std::min(low, sorted.front());
    high = std::max(high, sorted.back());
  }
  box->addSeries(boxes);
  box->createDefaultAxes();
  box->legend()->hide();

  // Histogram: 20 common bins, one bar set per controller.
  QChart* histogram = histogramView_->chart();
  resetChart(histogram, tr("%1: histogram").arg(metricTitle));
  constexpr int bins = 20;
  if (!(high > low)) high = low + 1.0;
  auto* bars = new QBarSeries;
  for (std::size_t c = 0; c < controllers; ++c) {
    std::vector<double> counts(bins, 0.0);
    for (double v : values[c]) counts[std::min(bins - 1, static_cast<int>((v - low) / (high - low) * bins))] += 1;
    auto* set = new QBarSet(QString::fromStdString(labels_[c]));
    if (!colours_.empty()) set->setColor(colours_[c % colours_.size()]);
    for (double n : counts) set->append(n);
    bars->append(set);
  }
  bars->setBarWidth(1.0);
  histogram->addSeries(bars);
  auto* categories = new QBarCategoryAxis;
  for (int b = 0; b < bins; ++b) categories->append(QString::number(low + (b + 0.5) * (high - low) / bins, 'g', 3));
  histogram->addAxis(categories, Qt::AlignBottom);
  bars->attachAxis(categories);
  auto* countAxis = new QValueAxis;
  countAxis->setTitleText(tr("draws"));
  histogram->addAxis(countAxis, Qt::AlignLeft);
  bars->attachAxis(countAxis);
  categories->setLabelsAngle(-90);

  // Scatter of the metric against the chosen factor; a click opens the nearest draw of that controller.
  QChart* scatter = scatterView_->chart();
  const QString factorName = shortFactorName(factorChoice_->currentText());
  resetChart(scatter, tr("%1 vs %2").arg(metricTitle, factorName));
  auto* xAxis = new QValueAxis;
  auto* yAxis = new QValueAxis;
  xAxis->setTitleText(factorName);
  yAxis->setTitleText(metricTitle);
  scatter->addAxis(xAxis, Qt::AlignBottom);
  scatter->addAxis(yAxis, Qt::AlignLeft);
  double xLow = INFINITY, xHigh = -INFINITY;
  for (std::size_t c = 0; c < controllers; ++c) {
    auto* series = new QScatterSeries;
    series->setName(QString::fromStdString(labels_[c]));
    series->setMarkerSize(5);
    if (!colours_.empty()) {
      series->setColor(colours_[c % colours_.size()]);
      series->setBorderColor(Qt::transparent);  // 1,000 bordered markers merge into a band
    }
    QList<QPointF> points;
    for (const auto& row : rows_)
      if (row.controller == static_cast<int>(c) && row.ok && std::isfinite(row.values[metricColumn])) {
        points.append({row.values[factorColumn], row.values[metricColumn]});
        xLow = std::min(xLow, row.values[factorColumn]);
        xHigh = std::max(xHigh, row.values[factorColumn]);
      }
    series->replace(points);
    scatter->addSeries(series);
    series->attachAxis(xAxis);
    series->attachAxis(yAxis);
    connect(series, &QScatterSeries::clicked, this, [this, c, metricColumn, factorColumn, xLow, xHigh, low, high](const QPointF& p) {
      const Row* nearest = nullptr;
      double best = INFINITY;
      for (const auto& row : rows_) {
        if (row.controller != static_cast<int>(c) || !row.ok) continue;
        const double dx = (row.values[factorColumn] - p.x()) / std::max(xHigh - xLow, 1e-300);
        const double dy = (row.values[metricColumn] - p.y()) / std::max(high - low, 1e-300);
        if (dx * dx + dy * dy < best) best = dx * dx + dy * dy, nearest = &row;
      }
      if (!nearest) return;
      Scenario scenario = sweep::scenarioForDraw(*spec_, nearest->draw);
      scenario.name = spec_->name + " draw " + std::to_string(nearest->draw);
      emit openDraw(scenario);
    });
  }
  // A margin of 5 % so the extreme draws do not sit on the frame; then ticks that fit (applyReadableTicks).
  if (xHigh > xLow) xAxis->setRange(xLow - 0.05 * (xHigh - xLow), xHigh + 0.05 * (xHigh - xLow));
  yAxis->setRange(low - 0.05 * (high - low), high + 0.05 * (high - low));
  applyReadableTicks(scatter);
  applyReadableTicks(box);

  pairsTable_->setRowCount(0);
  for (const auto& pair : pairs_) {
    if (pair.size() < 12 || pair[2] != metric) continue;
    const int r = pairsTable_->rowCount();
    pairsTable_->insertRow(r);
    auto number = [](const std::string& text) { return QString::number(std::strtod(text.c_str(), nullptr), 'g', 4); };
    pairsTable_->setItem(r, 0, item(QString::fromStdString(pair[0])));
    pairsTable_->setItem(r, 1, item(QString::fromStdString(pair[1])));
    pairsTable_->setItem(r, 2, item(QString::fromStdString(pair[3])));
    pairsTable_->setItem(r, 3, item(number(pair[4])));
    pairsTable_->setItem(r, 4, item(QString("[%1, %2]").arg(number(pair[5]), number(pair[6]))));
    pairsTable_->setItem(r, 5, item(number(pair[11])));
  }
}

}  // namespace armlab::gui
