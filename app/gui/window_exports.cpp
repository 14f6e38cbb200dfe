#include "window_exports.hpp"

#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QImage>
#include <QMenu>
#include <QPainter>
#include <QSaveFile>
#include <QSettings>
#include <QSpinBox>
#include <QUrl>
#include <cmath>
#include <set>
#include <stdexcept>

#include "armlab/control/registry.hpp"
#include "armlab/metrics/metrics.hpp"
#include "armlab/widgets/report_pdf.hpp"
#include "recording_export.hpp"

namespace armlab::gui {

namespace {

void writeText(const QString& path, const QString& text) {
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly) || file.write(text.toUtf8()) < 0 || !file.commit())
    throw std::runtime_error("cannot write " + path.toStdString() + ": " + file.errorString().toStdString());
}

QString joined(const std::vector<double>& values, const QString& unit) {
  QStringList parts;
  for (double v : values) parts << QString::number(v, 'g', 6);
  return parts.join(", ") + (unit.isEmpty() ? QString() : " " + unit);
}

QString robotName(const std::string& kind) {
  for (const RobotInfo& robot : robotKinds())
    if (robot.kind == kind) return QString::fromStdString(robot.displayName);
  return QString::fromStdString(kind);
}

QString trajectoryText(const TrajectorySpec& t) {
  if (t.kind == "thesis_4_103") return QStringLiteral("(4.103)–(4.104), §4.14");
  if (t.kind == "thesis_4_57") return QStringLiteral("0.3 + 0.1 sin t, (4.57), §4.6");
  if (t.kind == "thesis_5_25") return QStringLiteral("cos 2πt, sin 2πt, (5.25), §5.5");
  if (t.kind == "setpoint") return QStringLiteral("set point q_d = (%1)").arg(joined(t.setpoint, {}));
  if (t.kind == "expression") return QStringLiteral("q_d(t) = (%1)").arg(QString::fromStdString([&] {
    std::string all;
    for (const std::string& e : t.expressions) all += (all.empty() ? "" : "; ") + e;
    return all;
  }()));
  if (t.kind == "sines")
    return QStringLiteral("joint sines: offset (%1), amplitude (%2), frequency (%3) rad/s")
        .arg(joined(t.offset, {}), joined(t.amplitude, {}), joined(t.frequency, {}));
  return QString::fromStdString(t.kind);
}

QString disturbanceText(const DisturbanceSpec& d) {
  if (d.kind == "none") return QStringLiteral("none");
  if (d.kind == "thesis_4_59") return QStringLiteral("5 sin 3t, (4.59)");
  if (d.kind == "staged_c11") return QStringLiteral("staged 3 sin t / 5 sin 3t / 4 sin 5t (C11)");
  if (d.kind == "sine") return QStringLiteral("%1 sine terms").arg(d.terms.size());
  if (d.kind == "expression") {
    QStringList parts;
    for (const std::string& e : d.expressions) parts << QString::fromStdString(e);
    return QStringLiteral("τ_d(t) = (%1)").arg(parts.join("; "));
  }
  return QString::fromStdString(d.kind);
}

}  // namespace

WindowExports::WindowExports(QWidget* window, Source source) : QObject(window), window_(window), source_(std::move(source)) {
  const QSettings settings("ArmLab", "armlab");
  imageOptions_.size = settings.value("export/imageSize", QSize(1600, 1000)).toSize();
  imageOptions_.dpi = settings.value("export/imageDpi", 192.0).toDouble();
}

void WindowExports::setImageOptions(const widgets::ExportOptions& options) {
  imageOptions_ = options;
  QSettings settings("ArmLab", "armlab");
  settings.setValue("export/imageSize", options.size);
  settings.setValue("export/imageDpi", options.dpi);
}

void WindowExports::addMenuActions(QMenu* file) {
  QMenu* chartMenu = file->addMenu(tr("&Export chart"));
  // Listed when the menu opens: the charts follow the scenario's joints and the IK and LMI tabs.
  connect(chartMenu, &QMenu::aboutToShow, this, [this, chartMenu] {
    chartMenu->clear();
    QString group;
    for (const ExportableChart& chart : source_.charts()) {
      if (chart.group != group) {
        if (!group.isEmpty()) chartMenu->addSeparator();
        group = chart.group;
      }
      QWidget* view = chart.view;
      const QString stem = chart.stem;
      chartMenu->addAction(tr("%1…").arg(chart.title), this, [this, view, stem] {
        const QString path = QFileDialog::getSaveFileName(window_, tr("Export chart"), stem + ".png",
                                                          tr("PNG image (*.png);;SVG (*.svg);;PDF (*.pdf)"));
        if (!path.isEmpty()) exportChart(view, path, QFileInfo(path).suffix().toLower() == "png" ? imageOptions_ : widgets::ExportOptions{});
      });
    }
  });
  file->addAction(tr("Export &all charts to PDF (one page each)…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(window_, tr("Export all charts"), "charts.pdf", tr("PDF (*.pdf)"));
    if (!path.isEmpty()) exportAllChartsPdf(path);
  });
  file->addAction(tr("Export all charts as one &figure…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(window_, tr("Export figure"), "figure.png",
                                                      tr("PNG image (*.png);;SVG (*.svg);;PDF (*.pdf)"));
    if (!path.isEmpty()) exportChartGrid(path, imageOptions_.dpi, "dynamics");
  });
  file->addAction(tr("Image size and resolution…"), this, [this] {
    QDialog dialog(window_);
    dialog.setWindowTitle(tr("PNG export"));
    auto* form = new QFormLayout(&dialog);
    auto* width = new QSpinBox;
    auto* height = new QSpinBox;
    for (QSpinBox* spin : {width, height}) spin->setRange(64, 16384), spin->setSuffix(tr(" px"));
    width->setValue(imageOptions_.size.width());
    height->setValue(imageOptions_.size.height());
    auto* dpi = new QDoubleSpinBox;
    dpi->setRange(24, 2400);
    dpi->setDecimals(0);
    dpi->setValue(imageOptions_.dpi);
    dpi->setToolTip(tr("Text and lines scale with the resolution: 1600 × 1000 px at 192 dpi is an 8.3 × 5.2 in figure"));
    form->addRow(tr("Width"), width);
    form->addRow(tr("Height"), height);
    form->addRow(tr("Resolution [dpi]"), dpi);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    form->addRow(buttons);
    if (dialog.exec() == QDialog::Accepted) setImageOptions({QSize(width->value(), height->value()), dpi->value()});
  });
  file->addSeparator();
  file->addAction(tr("Export recording to &CSV…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(window_, tr("Export CSV"), "recording.csv", tr("CSV (*.csv)"));
    if (!path.isEmpty()) exportCsv(path, false);
  });
  file->addAction(tr("Export &zoomed range to CSV…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(window_, tr("Export CSV"), "recording_range.csv", tr("CSV (*.csv)"));
    if (!path.isEmpty()) exportCsv(path, true);
  });
  file->addAction(tr("Export recording to &MAT-file…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(window_, tr("Export MAT-file"), "recording.mat", tr("MATLAB (*.mat)"));
    if (!path.isEmpty()) exportMat(path);
  });
  file->addAction(tr("Write comparison &report…"), this, [this] {
    const QString folder = QFileDialog::getExistingDirectory(window_, tr("Report folder"));
    if (!folder.isEmpty()) writeReport(folder);
  });
}

bool WindowExports::guarded(const QString& failure, const QString& success, const std::function<void()>& work) {
  try {
    work();
  } catch (const std::exception& e) {
    emit failed(failure.arg(QString::fromUtf8(e.what())));
    return false;
  }
  emit done(success);
  return true;
}

std::vector<ExportableChart> WindowExports::chartsOf(const QString& group) const {
  std::vector<ExportableChart> out;
  for (const ExportableChart& chart : source_.charts())
    if (group.isEmpty() || chart.group == group) out.push_back(chart);
  return out;
}

bool WindowExports::exportChart(QWidget* view, const QString& path, const widgets::ExportOptions& options) {
  return guarded(QStringLiteral("%1"), tr("Wrote %1").arg(path), [&] {
    if (!view) throw std::runtime_error("export " + path.toStdString() + ": there is no such chart");
    widgets::exportWidget(view, path, options);
  });
}

bool WindowExports::exportAllChartsPdf(const QString& path, const QString& group) {
  return guarded(QStringLiteral("%1"), tr("Wrote %1").arg(path), [&] {
    QList<QWidget*> views;
    for (const ExportableChart& chart : chartsOf(group)) views << chart.view;
    // Pages of a common size, large enough for every legend entry.
    widgets::exportPdfPages(views, path, {QSize(800, 500), 96.0});
  });
}

bool WindowExports::exportChartGrid(const QString& path, double dpi, const QString& group) {
  return guarded(QStringLiteral("%1"), tr("Wrote %1").arg(path), [&] {
    QList<QWidget*> views;
    const std::vector<ExportableChart> charts = chartsOf(group);
    for (const ExportableChart& chart : charts) views << chart.view;
    // The dynamics charts keep their on-screen arrangement: three rows (position, error, torque at first), one column
    // per joint (whatever signal each shows: the stems follow the signal, not the row).
    int dynamics = 0;
    for (const ExportableChart& chart : charts) dynamics += chart.group == QStringLiteral("dynamics");
    const int columns = dynamics / 3;
    widgets::exportGrid(views, std::max(1, columns > 0 ? columns : std::min<int>(3, static_cast<int>(views.size()))), QSize(560, 360), path, dpi);
  });
}

QStringList WindowExports::perRunPaths(const QString& path, const QStringList& labels) {
  if (labels.size() <= 1) return {path};
  const QFileInfo info(path);
  const QString suffix = info.suffix().isEmpty() ? QStringLiteral("csv") : info.suffix();
  QStringList paths;
  std::set<QString> used;
  for (const QString& label : labels) {
    QString stem = widgets::fileStem(label);
    for (int n = 2; used.count(stem); ++n) stem = widgets::fileStem(label) + QStringLiteral("-%1").arg(n);
    used.insert(stem);
    paths << info.dir().filePath(info.completeBaseName() + "_" + stem + "." + suffix);
  }
  return paths;
}

bool WindowExports::exportCsv(const QString& path, bool zoomedRangeOnly) {
  double from = -1e300, to = 1e300;
  if (zoomedRangeOnly) source_.visibleTimeRange(from, to);
  return guarded(tr("CSV export failed: %1"), tr("Wrote %1").arg(path), [&] {
    const QStringList paths = perRunPaths(path, source_.labels());
    source_.visitRecordings([&](std::size_t c, const Recording& recording) {
      writeCsvAtomically(recording, paths.value(static_cast<int>(c), path).toStdString(), from, to);
    });
  });
}

bool WindowExports::exportMat(const QString& path) {
  return guarded(tr("MAT export failed: %1"), tr("Wrote %1").arg(path), [&] {
    const QStringList names = source_.labels();
    MatFileWriter writer(path.toStdString());
    source_.visitRecordings([&](std::size_t c, const Recording& recording) {
      writer.add(names.value(static_cast<int>(c)).toStdString(), recording);
    });
    writer.commit();
  });
}

QString markdownCell(const QString& text) {
  QString out;
  for (const QChar c : text) {
    // '|' ends a table cell (the "max |e|" metric split the table), the others start emphasis, code or HTML.
    // Intraword '_' (τ_d, t_s) is plain text in GitHub's Markdown, and stays readable unescaped.
    if (c == '|' || c == '\\' || c == '*' || c == '`' || c == '<') out += '\\';
    out += c;
  }
  return out;
}

ReportContent describeRun(const Scenario& s, const QStringList& labels, double simulatedTime) {
  ReportContent report;
  const QString robot = robotName(s.robot.kind);
  report.title = QStringLiteral("%1: %2").arg(robot, labels.join(QStringLiteral(" vs ")));
  QStringList controllers;
  for (std::size_t c = 0; c < s.controllers.size(); ++c) {
    QStringList gains;
    for (const auto& [name, values] : s.controllers[c].parameters) gains << QString::fromStdString(name) + " = " + joined(values, {});
    controllers << labels.value(static_cast<int>(c), QString::fromStdString(s.controllers[c].kind)) +
                       (gains.isEmpty() ? QString() : " (" + gains.join(", ") + ")");
  }
  const auto& u = s.perturbations.uncertainty;
  report.scenarioLines << QStringLiteral("Robot: %1, %2 parameters, gravity %3").arg(robot, QString::fromStdString(s.robot.parameterForm),
                                                                                    s.robot.gravity ? "on" : "off (horizontal plane, C13)")
                       << QStringLiteral("Controllers: %1").arg(controllers.join("; "))
                       << QStringLiteral("Trajectory: %1").arg(trajectoryText(s.trajectory))
                       << QStringLiteral("Initial condition: %1").arg(s.initialCondition.kind == "rest"
                                                                          ? QStringLiteral("at rest at (%1) rad").arg(joined(s.initialCondition.position, {}))
                                                                          : QStringLiteral("on the trajectory"))
                       << QStringLiteral("Disturbance τ_d: %1").arg(disturbanceText(s.perturbations.disturbance))
                       << QStringLiteral("Model uncertainty: mass %1 %, viscous friction %2 %, Coulomb friction %3 %%4")
                              .arg(u.massPercent).arg(u.viscousPercent).arg(u.coulombPercent)
                              .arg(u.linkMassPercent.empty() ? QString() : ", link masses (" + joined(u.linkMassPercent, "%") + ")")
                       << QStringLiteral("Payload: %1 kg from t = %2 s").arg(s.perturbations.payloadMass).arg(s.perturbations.payloadTime)
                       << QStringLiteral("Measurement noise: q ±%1 rad, q̇ ±%2 rad/s").arg(s.perturbations.positionNoise).arg(s.perturbations.velocityNoise)
                       << QStringLiteral("Simulation: %1, step %2 s, %3 s of %4 s run, seed %5")
                              .arg(QString::fromUtf8(integratorName(s.simulation.scheme)))
                              .arg(s.simulation.step).arg(simulatedTime).arg(s.simulation.duration).arg(s.seed);
  if (!s.name.empty() && s.name != "untitled")
    report.scenarioLines << QStringLiteral("Opened from the scenario \"%1\"%2 (the settings above are those run)")
                                .arg(QString::fromStdString(s.name), s.description.empty() ? QString() : ": " + QString::fromStdString(s.description));
  report.header << QStringLiteral("controller") << QStringLiteral("joint");
  for (const MetricDescriptor& d : metricDescriptors()) report.header << QStringLiteral("%1 [%2]").arg(d.label, d.unit);
  report.footer = QStringLiteral("Full-rate data in run_*.csv, the metrics with every digit in metrics.csv, the scenario in scenario.json "
                                 "(armlab-cli run scenario.json reproduces the numbers).");
  return report;
}

QString reportMarkdown(const ReportContent& r) {
  QString md = QStringLiteral("# %1\n\n").arg(markdownCell(r.title));
  for (const QString& line : r.scenarioLines) md += QStringLiteral("- %1\n").arg(markdownCell(line));
  md += "\n";
  QStringList cells;
  for (const QString& h : r.header) cells << markdownCell(h);
  md += "| " + cells.join(" | ") + " |\n|";
  for (int i = 0; i < r.header.size(); ++i) md += i < 2 ? "---|" : "---:|";
  md += "\n";
  for (const QStringList& row : r.rows) {
    cells.clear();
    for (const QString& c : row) cells << markdownCell(c);
    md += "| " + cells.join(" | ") + " |\n";
  }
  md += "\n";
  for (int i = 0; i < r.figures.size(); ++i)
    md += QStringLiteral("![%1](%2)\n\n").arg(markdownCell(r.figureTitles.value(i)), QString::fromLatin1(QUrl::toPercentEncoding(r.figures[i], "/.")));
  md += markdownCell(r.footer) + "\n";
  return md;
}

QString reportHtml(const ReportContent& r) {
  const auto e = [](const QString& text) { return text.toHtmlEscaped(); };
  QString html = QStringLiteral("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>%1</title>\n"
                                "<style>body{font-family:sans-serif;max-width:1200px;margin:1em auto}"
                                "table{border-collapse:collapse}td,th{border:1px solid #999;padding:2px 4px;font-size:8pt}"
                                "td.n{text-align:right}img{max-width:49%%}</style></head><body>\n<h1>%1</h1>\n<ul>\n").arg(e(r.title));
  for (const QString& line : r.scenarioLines) html += QStringLiteral("<li>%1</li>\n").arg(e(line));
  html += "</ul>\n<table>\n<tr>";
  for (const QString& h : r.header) html += QStringLiteral("<th>%1</th>").arg(e(h));
  html += "</tr>\n";
  for (const QStringList& row : r.rows) {
    html += "<tr>";
    for (int i = 0; i < row.size(); ++i) html += QString(i < 2 ? "<td>%1</td>" : "<td class=\"n\">%1</td>").arg(e(row[i]));
    html += "</tr>\n";
  }
  html += "</table>\n<p>\n";
  for (int i = 0; i < r.figures.size(); ++i)
    html += QStringLiteral("<img src=\"%1\" alt=\"%2\" title=\"%2\" width=\"500\">\n").arg(e(r.figures[i]), e(r.figureTitles.value(i)));
  html += QStringLiteral("</p>\n<p>%1</p>\n</body></html>\n").arg(e(r.footer));
  return html;
}

bool WindowExports::writeReport(const QString& folder) {
  return guarded(tr("Report failed: %1"), tr("Report written to %1").arg(folder), [&] {
    QDir dir(folder);
    if (!dir.exists() && !QDir().mkpath(folder)) throw std::runtime_error("cannot create the folder " + folder.toStdString());
    const Scenario& scenario = source_.scenario();
    const QStringList names = source_.labels();
    ReportContent report = describeRun(scenario, names, source_.simulatedTime());
    for (const ExportableChart& chart : chartsOf("dynamics")) {
      widgets::exportWidget(chart.view, dir.filePath(chart.stem + ".png"), {QSize(1120, 720), 192.0});
      widgets::exportWidget(chart.view, dir.filePath(chart.stem + ".svg"), {QSize(560, 360), 96.0});
      report.figures << chart.stem + ".png";
      report.figureTitles << chart.title;
    }
    const auto& descriptors = metricDescriptors();
    QString csv = "controller,joint";
    for (const MetricDescriptor& d : descriptors) csv += QStringLiteral(",%1 [%2]").arg(d.key, d.unit);
    csv += "\n";
    const QStringList runPaths = perRunPaths(dir.filePath("run.csv"), names);
    const MetricsOptions options = scenario.metrics;
    source_.visitRecordings([&](std::size_t c, const Recording& recording) {
      if (recording.rowCount() < 2) return;
      const RunMetrics metrics = computeMetrics(recording, options);
      const QString label = names.value(static_cast<int>(c));
      for (std::size_t j = 0; j < metrics.joints.size(); ++j) {
        QString quoted = label;
        csv += QStringLiteral("\"%1\",%2").arg(quoted.replace('"', "\"\"")).arg(j + 1);
        QStringList row{label, QString::number(j + 1)};
        for (const MetricDescriptor& d : descriptors) {
          const double v = metrics.joints[j].*(d.member);
          csv += QStringLiteral(",%1").arg(v, 0, 'g', 10);
          row << (std::isfinite(v) ? QString::number(v, 'g', 4) : QStringLiteral("never"));
        }
        csv += "\n";
        report.rows.push_back(row);
      }
      // run_<label>.csv for several runs (distinct stems), run.csv for one.
      QString runPath = runPaths.value(static_cast<int>(c));
      if (names.size() > 1) runPath = dir.filePath("run_" + QFileInfo(runPath).completeBaseName().section('_', 1) + ".csv");
      writeCsvAtomically(recording, runPath.toStdString());
    });
    writeText(dir.filePath("metrics.csv"), csv);
    writeText(dir.filePath("report.md"), reportMarkdown(report));
    const QString html = reportHtml(report);
    writeText(dir.filePath("report.html"), html);
    // The same HTML as PDF (Qt's rich-text engine, the figures loaded from the folder); landscape, as the metrics
    // table is 14 columns wide.
    widgets::printHtmlToPdf(html, dir.absolutePath(), dir.filePath("report.pdf"), report.title, QPageLayout::Landscape);
    saveScenario(scenario, dir.filePath("scenario.json").toStdString());
  });
}

}  // namespace armlab::gui
