#pragma once
// The workbench's exports and the comparison report (issue 11, item 5), out of the main window: one chart or all of
// them (PNG at a chosen size and DPI, SVG, PDF; all charts as one multi-page PDF or one figure grid), the
// recording as CSV and MAT-file, and the report (Markdown, HTML, PDF, with every figure). The window hands over
// what it shows through a Source; results and failures come back as signals (status bar, error banner).
#include <QObject>
#include <QString>
#include <QStringList>
#include <functional>
#include <vector>

#include "armlab/scenario/scenario.hpp"
#include "armlab/sim/recording.hpp"
#include "armlab/widgets/chart_export.hpp"

class QMenu;
class QWidget;

namespace armlab::gui {

/// A chart the window can export: its view, a title for menus and the report, and the file stem.
struct ExportableChart {
  QWidget* view = nullptr;
  QString title;  ///< e.g. "Joint 1 torque", "IK: task error"
  QString stem;   ///< e.g. "torque_q1", "ik_task_error"
  QString group;  ///< "dynamics", "inverse kinematics", "LMI"
};

class WindowExports : public QObject {
  Q_OBJECT
 public:
  using RecordingVisitor = std::function<void(std::size_t run, const Recording& recording)>;
  /// What the window shows, asked for at the moment of an export.
  struct Source {
    std::function<const Scenario&()> scenario;                  ///< the scenario of the runs shown (gains as tuned)
    std::function<QStringList()> labels;                       ///< the runs' legend labels, in run order
    std::function<std::vector<ExportableChart>()> charts;      ///< every exportable chart, dynamics first
    std::function<void(const RecordingVisitor&)> visitRecordings;  ///< one run's whole recording at a time
    std::function<double()> simulatedTime;                     ///< how far the runs got
    std::function<void(double&, double&)> visibleTimeRange;    ///< the charts' time axis (zoomed CSV)
  };
  WindowExports(QWidget* window, Source source);

  /// The File menu's export entries (charts listed when the menu opens, so they follow the scenario's joints).
  void addMenuActions(QMenu* file);

  bool exportChart(QWidget* view, const QString& path, const widgets::ExportOptions& options = {});
  /// Every chart of `group` (empty: all) as the pages of one PDF, or as one figure grid (PNG/SVG/PDF by suffix).
  bool exportAllChartsPdf(const QString& path, const QString& group = {});
  bool exportChartGrid(const QString& path, double dpi = 96.0, const QString& group = {});
  bool exportCsv(const QString& path, bool zoomedRangeOnly);
  bool exportMat(const QString& path);
  /// report.md, report.html and report.pdf with every chart (PNG and SVG), metrics.csv, scenario.json and the
  /// full-rate run_<label>.csv files in `folder`.
  bool writeReport(const QString& folder);

  /// The PNG options the menu's entries use (set through the "Image size…" dialog, kept in QSettings).
  widgets::ExportOptions imageOptions() const { return imageOptions_; }
  void setImageOptions(const widgets::ExportOptions& options);

  /// One file per run: `path` itself for one run, else <stem>_<label stem>.<suffix>, the label stems made distinct.
  static QStringList perRunPaths(const QString& path, const QStringList& labels);

 signals:
  void failed(const QString& message);
  void done(const QString& message);

 private:
  bool guarded(const QString& failure, const QString& success, const std::function<void()>& work);
  std::vector<ExportableChart> chartsOf(const QString& group) const;
  QWidget* window_;
  Source source_;
  widgets::ExportOptions imageOptions_;
};

/// The comparison report's text, from the scenario actually run (not the name it was opened under) and the metrics
/// of each run. Markdown escapes '|' (the "max |e|" metric) so the table renders; HTML is the same content.
struct ReportContent {
  QString title;
  QStringList scenarioLines;  ///< robot, controllers, trajectory, perturbations, simulation: one line each
  QStringList header;         ///< controller, joint, then each metric with its unit
  std::vector<QStringList> rows;
  QStringList figures;        ///< file names of the figures (PNG), with their titles in figureTitles
  QStringList figureTitles;
  QString footer;
};
ReportContent describeRun(const Scenario& scenario, const QStringList& labels, double simulatedTime);
QString reportMarkdown(const ReportContent& report);
QString reportHtml(const ReportContent& report);
/// Escapes Markdown's table and inline specials ('|', '\\', '*', '`', '<') in a cell's text.
QString markdownCell(const QString& text);

}  // namespace armlab::gui
