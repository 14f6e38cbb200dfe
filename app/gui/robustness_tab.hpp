#pragma once
// The Robustness tab (issue 12, item 5): a sweep of the current scenario (or a sweep preset) run on a worker thread
// with the core engine (core/armlab/sweep, the same rows as armlab-cli sweep), then per controller a box plot
// (5/25/50/75/95 %) and a histogram of the chosen metric, a scatter of the metric against a drawn factor, and the
// paired-difference table. Clicking a point of the scatter opens that draw as an ordinary run (openDraw).
#include <QColor>
#include <QWidget>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "armlab/scenario/scenario.hpp"
#include "armlab/sweep/sweep_spec.hpp"

class QChartView;
class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QTimer;

namespace armlab::gui {

class RobustnessTab : public QWidget {
  Q_OBJECT
 public:
  explicit RobustnessTab(QWidget* parent = nullptr);
  ~RobustnessTab() override;
  /// The scenario the "current scenario" sweep starts from (the window's).
  void setScenario(const Scenario& scenario) { scenario_ = scenario; }
  /// The box plot, histogram and scatter, for the window's chart exports.
  std::vector<QChartView*> chartViews() const { return {boxView_, histogramView_, scatterView_}; }
  /// Controller i is drawn in colours[i % size] (the dynamics tab's palette); empty: the chart theme's.
  void setControllerColours(std::vector<QColor> colours) { colours_ = std::move(colours); }
  /// Chooses the sweep: 0 = the current scenario with the factor table, 1… = the sweep presets in order.
  void selectSweep(int index);
  /// Starts the sweep in the background; false (and failed()) on a bad factor table.
  bool run();
  void stop() { stopRequested_ = true; }
  bool busy() const { return worker_.joinable() && !finished_; }
  std::uint64_t drawsDone() const { return drawsDone_; }
  /// Rows loaded after the last finished sweep (draw-major, every controller of a draw together).
  std::size_t rowCount() const { return rows_.size(); }

 signals:
  /// The user clicked a draw: its scenario, to run as an ordinary run.
  void openDraw(const armlab::Scenario& scenario);
  void failed(const QString& message);
  void finished();

 private:
  struct Row {
    std::uint64_t draw = 0;
    int controller = 0;
    bool ok = false;
    std::vector<double> values;  // every column after "label" as a number (status: 0 ok)
  };
  std::string specJson() const;
  void poll();
  void loadResults();
  void showResults();
  void fillFactorTable(const sweep::SweepSpec& spec);

  QComboBox* sweepChoice_;
  QTableWidget* factorTable_;
  QSpinBox* draws_;
  QSpinBox* threads_;
  QPushButton* runButton_;
  QPushButton* stopButton_;
  QProgressBar* progress_;
  QLabel* status_;
  QComboBox* metricChoice_;
  QComboBox* factorChoice_;
  QChartView* boxView_;
  QChartView* histogramView_;
  QChartView* scatterView_;
  QTableWidget* pairsTable_;
  QTimer* pollTimer_;

  Scenario scenario_;
  std::vector<QColor> colours_;
  std::optional<sweep::SweepSpec> spec_;
  std::string folder_;
  std::thread worker_;
  std::atomic<bool> finished_{true};
  std::atomic<bool> stopRequested_{false};
  std::atomic<std::uint64_t> drawsDone_{0};
  std::uint64_t drawsTotal_ = 0;
  std::string workerError_;
  bool complete_ = false;

  std::vector<std::string> columns_;  // rows.csv columns after "label"
  std::vector<std::string> labels_;
  std::vector<Row> rows_;
  std::vector<std::vector<std::string>> pairs_;  // pairs.csv records
};

}  // namespace armlab::gui
