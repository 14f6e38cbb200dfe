#pragma once
// The live IAE (eq. (4.102)) per controller and joint as bars on a log axis and a table; after a run, the full metrics table
// (metricDescriptors(), computed from the recording).
#include <QColor>
#include <QElapsedTimer>
#include <QStringList>
#include <QWidget>
#include <vector>

#include "armlab/kinematics/kinematic_chain.hpp"
#include "armlab/metrics/metrics.hpp"

class QTableWidget;
class QBarSet;
class QBarSeries;
class QChartView;
class QBarCategoryAxis;
class QLogValueAxis;

namespace armlab::widgets {

class MetricsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit MetricsPanel(QWidget* parent = nullptr);
  /// Controllers in legend order with their colours, and the joint count.
  void setControllers(const QStringList& labels, const std::vector<QColor>& colours, int dof);
  /// The joint types, for the units (rad·s or m·s, N·m or N); revolute where not given. Call before setControllers.
  void setJointTypes(const std::vector<JointType>& types) { jointTypes_ = types; }
  /// Live IAE (rad·s), iae[controller][joint]. The table's numbers change at most at 4 Hz, and not in this call
  /// if `tableMayChange` is false (the caller's frame is busy); they follow in a later call.
  void setLiveIae(const std::vector<std::vector<double>>& iae, bool tableMayChange = true);
  /// What the last setLiveIae changed (the benchmark mode tells slow frames apart with it).
  struct LiveIaeChange {
    bool tableChanged = false;
    bool axisChanged = false;
    int barsReplaced = 0;
  };
  const LiveIaeChange& lastLiveIaeChange() const { return lastChange_; }
  /// Run status shown next to the live IAE (e.g. "running", "finished", "diverged").
  void setStatus(int controller, const QString& status);
  /// Final metrics per controller (empty RunMetrics: not finished); replaces the table's columns.
  void setFinalMetrics(const std::vector<RunMetrics>& metrics);
  QTableWidget* table() const { return table_; }
  QChartView* barChart() const { return barView_; }
  QLogValueAxis* iaeAxis() const { return barAxis_; }

 private:
  QTableWidget* table_;
  QChartView* barView_;
  QBarSeries* bars_ = nullptr;
  std::vector<QBarSet*> barSets_;
  QBarCategoryAxis* categories_ = nullptr;
  QLogValueAxis* barAxis_ = nullptr;
  QStringList labels_;
  std::vector<QColor> colours_;
  double decadeLow_ = 0, decadeHigh_ = 0;  ///< the whole decades the IAE axis shows
  int dof_ = 0;
  std::vector<JointType> jointTypes_;
  /// `unit` (a revolute joint's) as it reads on joint j.
  QString unitOf(const char* unit, std::size_t joint) const;
  QElapsedTimer sinceTableUpdate_;
  LiveIaeChange lastChange_;
};

}  // namespace armlab::widgets
