#pragma once
// The LMI panel (issue 3, item 7): set the gain bound ȳ, see the γ-vs-bound trade-off (E14: the synthesized
// gains sit on the bound), and apply the synthesized kp, kv to the P-SMC or hybrid controllers of the scenario.
// SDP solves run off the GUI thread.
#include <QWidget>
#include <atomic>
#include <optional>
#include <thread>
#include <vector>

#include "armlab/lmi/gain_lmi.hpp"

class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QChartView;
class QLineSeries;
class QScatterSeries;

namespace armlab::gui {

class LmiTab : public QWidget {
  Q_OBJECT
 public:
  explicit LmiTab(QWidget* parent = nullptr);
  ~LmiTab() override;
  void setDof(int dof) { dof_ = dof; }
  /// The γ-vs-bound chart (for export).
  QChartView* chartView() const { return chartView_; }
  /// Computes the trade-off curve over 1…1000 and the synthesis at the current bound, in the background.
  void compute();
  bool busy() const { return worker_.joinable() && !done_; }
  const std::optional<lmi::GainSynthesis>& synthesis() const { return synthesis_; }
  const std::vector<lmi::TradeOffPoint>& curve() const { return curve_; }

 signals:
  /// The user asked to apply these gains (per joint) to the P-SMC / hybrid controllers and re-run.
  void applyGains(const std::vector<double>& kp, const std::vector<double>& kv);
  void failed(const QString& message);
  void computed();

 private:
  void showResults();
  QDoubleSpinBox* bound_;
  QPushButton* computeButton_;
  QPushButton* applyButton_;
  QLabel* summary_;
  QChartView* chartView_;
  QLineSeries* curveSeries_;
  QScatterSeries* chosen_;
  int dof_ = 2;
  std::thread worker_;
  std::atomic<bool> done_{true};
  std::optional<lmi::GainSynthesis> synthesis_;
  std::vector<lmi::TradeOffPoint> curve_;
};

}  // namespace armlab::gui
