// armlab-figures --manifest FILE: the drawing jobs of 'armlab-cli replicate' (issue 14) in one Qt process, so the
// offscreen platform starts once for every figure and for the report's PDF.
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

#include "armlab/util/error.hpp"
#include "armlab/widgets/chart_export.hpp"
#include "armlab/widgets/chart_style.hpp"
#include "armlab/widgets/decimation.hpp"
#include "armlab/widgets/legend_strip.hpp"
#include "armlab/widgets/report_pdf.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "figures.hpp"

namespace armlab::figures {

namespace {

QString field(const QJsonObject& job, const char* key) {
  require(job.value(key).isString(), std::string("armlab-figures: manifest job needs the text key '") + key + "'");
  return job.value(key).toString();
}

/// A long-format CSV as written by 'armlab-cli ik --csv': a "run" column, then numbers (t first).
struct LongCsv {
  std::vector<std::string> columns;                              // without "run"
  std::map<std::string, std::vector<std::vector<double>>> runs;  // run → column → values
  std::vector<std::string> runOrder;
};

LongCsv readLongCsv(const std::string& path) {
  std::ifstream in(path);
  require(static_cast<bool>(in), "armlab-figures: cannot read " + path);
  LongCsv csv;
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  std::string name;
  std::getline(header, name, ',');
  require(name == "run", "armlab-figures: " + path + ": the first column must be 'run'");
  while (std::getline(header, name, ',')) csv.columns.push_back(name);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string run, cell;
    std::getline(row, run, ',');
    auto [entry, added] = csv.runs.try_emplace(run, csv.columns.size());
    if (added) csv.runOrder.push_back(run);
    for (std::size_t c = 0; c < csv.columns.size() && std::getline(row, cell, ','); ++c)
      entry->second[c].push_back(std::stod(cell));
  }
  require(!csv.runOrder.empty() && !csv.columns.empty() && csv.columns.front() == "t",
          "armlab-figures: " + path + ": no rows, or no t column");
  return csv;
}

QColor seriesColour(std::size_t index) {
  static const QColor palette[] = {QColor("#1f77b4"), QColor("#d62728"), QColor("#2ca02c"), QColor("#ff7f0e"),
                                   QColor("#9467bd"), QColor("#8c564b"), QColor("#e377c2"), QColor("#17becf")};
  return palette[index % (sizeof palette / sizeof palette[0])];
}

QList<QPointF> decimated(const std::vector<double>& t, const std::vector<double>& v, int width) {
  const widgets::SampleView samples{t.data(), v.data(), v.data(), std::min(t.size(), v.size())};
  return widgets::decimateMinMax(samples, t.empty() ? 0.0 : t.front(), t.empty() ? 1.0 : t.back(), std::max(64, width));
}

double endTime(const LongCsv& csv) {
  double tEnd = 1e-3;
  for (const std::string& run : csv.runOrder)
    if (const auto& t = csv.runs.at(run)[0]; !t.empty()) tEnd = std::max(tEnd, t.back());
  return tEnd;
}

void writeFormats(const QStringList& formats, const QDir& out, const QString& stem, const std::function<void(const QString&)>& write) {
  for (const QString& format : formats) {
    const QString path = out.filePath(stem + "." + format);
    write(path);
    std::cout << "wrote " << path.toStdString() << '\n';
  }
}

/// A figure of stacked panels, one per entry of the spec's "panels" ({column, title, y_label}): every run's curve of
/// that column, coloured by run, under one legend of the runs.
void drawPanels(const LongCsv& csv, const QJsonObject& spec, const QDir& out, const QStringList& formats, QSize size) {
  const QJsonArray panels = spec.value("panels").toArray();
  require(!panels.isEmpty(), "armlab-figures: 'panels' needs at least one panel");
  std::vector<widgets::SeriesStyle> styles;
  for (std::size_t r = 0; r < csv.runOrder.size(); ++r)
    styles.push_back({QString::fromStdString(csv.runOrder[r]), seriesColour(r), false, true});
  const double tEnd = endTime(csv);
  std::vector<std::unique_ptr<widgets::TimeSeriesChart>> charts;
  QList<QWidget*> views;
  for (const QJsonValue& value : panels) {
    const QJsonObject panel = value.toObject();
    const std::string column = field(panel, "column").toStdString();
    const auto found = std::find(csv.columns.begin(), csv.columns.end(), column);
    require(found != csv.columns.end(), "armlab-figures: no column " + column + " in " + field(spec, "stem").toStdString());
    const std::size_t index = static_cast<std::size_t>(found - csv.columns.begin());
    auto chart = std::make_unique<widgets::TimeSeriesChart>(field(spec, "title") + ": " + field(panel, "title"), field(panel, "y_label"));
    chart->resize(size.width(), size.height() / 2);
    chart->setSeries(styles);
    chart->setFollowing(false);
    chart->setTimeRange(0.0, tEnd);
    for (std::size_t r = 0; r < csv.runOrder.size(); ++r) {
      const auto& data = csv.runs.at(csv.runOrder[r]);
      chart->setPoints(static_cast<int>(r), decimated(data[0], data[index], size.width()));
    }
    chart->fitValueAxisToVisible();
    chart->chart()->legend()->hide();
    views << chart.get();
    charts.push_back(std::move(chart));
  }
  widgets::LegendStrip legend(styles);
  writeFormats(formats, out, field(spec, "stem"), [&](const QString& path) {
    widgets::exportGrid(views, 1, QSize(size.width(), size.height() / 2), path, 96.0, &legend);
  });
}

/// One chart per entry of "charts": every column starting with its "prefix", for every run, against t; or, with
/// "panels", one stacked figure of a panel per listed column.
void drawSeries(const QJsonObject& job, const QStringList& formats, QSize size) {
  const LongCsv csv = readLongCsv(field(job, "csv").toStdString());
  const QDir out(field(job, "out"));
  if (!out.exists() && !QDir().mkpath(out.path())) throw std::runtime_error("armlab-figures: cannot create " + out.path().toStdString());
  const QJsonArray charts = job.value("charts").toArray();
  require(!charts.isEmpty(), "armlab-figures: a series job needs 'charts'");
  for (const QJsonValue& value : charts) {
    const QJsonObject spec = value.toObject();
    if (spec.contains("panels")) {
      drawPanels(csv, spec, out, formats, size);
      continue;
    }
    const std::string prefix = field(spec, "prefix").toStdString();
    std::vector<std::size_t> selected;
    for (std::size_t c = 1; c < csv.columns.size(); ++c)
      if (csv.columns[c].rfind(prefix, 0) == 0) selected.push_back(c);
    require(!selected.empty(), "armlab-figures: no column of " + field(job, "csv").toStdString() + " starts with " + prefix);
    widgets::TimeSeriesChart chart(field(spec, "title"), field(spec, "y_label"));
    chart.resize(size);
    std::vector<widgets::SeriesStyle> styles;
    std::vector<QList<QPointF>> points;
    for (std::size_t r = 0; r < csv.runOrder.size(); ++r) {
      const auto& data = csv.runs.at(csv.runOrder[r]);
      for (std::size_t k = 0; k < selected.size(); ++k) {
        const QString name = QString::fromStdString(csv.runOrder[r] + " " + csv.columns[selected[k]].substr(prefix.size()));
        // Colour by column, dashes for the second run: the runs of one figure are told apart by the dash.
        styles.push_back({name, seriesColour(k).darker(100 + 30 * static_cast<int>(r)), r % 2 == 1, true});
        points.push_back(decimated(data[0], data[selected[k]], size.width()));
      }
    }
    chart.setSeries(styles);
    chart.setFollowing(false);
    chart.setTimeRange(0.0, endTime(csv));
    for (std::size_t i = 0; i < points.size(); ++i) chart.setPoints(static_cast<int>(i), points[i]);
    chart.fitValueAxisToVisible();
    writeFormats(formats, out, field(spec, "stem"), [&](const QString& path) { widgets::exportWidget(&chart, path, {size, 96.0}); });
  }
}

}  // namespace

int runManifest(const std::string& path) {
  QFile file(QString::fromStdString(path));
  require(file.open(QIODevice::ReadOnly), "armlab-figures: cannot read the manifest " + path);
  QJsonParseError error{};
  const QJsonDocument document = QJsonDocument::fromJson(file.readAll(), &error);
  require(error.error == QJsonParseError::NoError && document.isObject(),
          "armlab-figures: " + path + ": not a JSON object (" + error.errorString().toStdString() + ")");
  const QJsonObject manifest = document.object();
  QStringList formats;
  for (const QJsonValue& format : manifest.value("formats").toArray()) formats << format.toString();
  if (formats.isEmpty()) formats = {"svg", "pdf", "png"};
  for (const QString& format : formats)
    require(format == "svg" || format == "pdf" || format == "png",
            "armlab-figures: manifest format '" + format.toStdString() + "' (svg, pdf, png)");
  const QSize size(manifest.value("width").toInt(800), manifest.value("height").toInt(500));
  int exitCode = 0;
  for (const QJsonValue& value : manifest.value("jobs").toArray()) {
    const QJsonObject job = value.toObject();
    const QString kind = field(job, "kind");
    if (kind == "scenario") {
      const Scenario scenario = loadScenario(field(job, "scenario").toStdString());
      QStringList thesisFigures;
      for (const QJsonValue& figure : job.value("thesis_figures").toArray()) thesisFigures << figure.toString();
      exitCode = std::max(exitCode, drawScenarioCharts(scenario, field(job, "out"), formats, size, 96.0, false, thesisFigures,
                                                       job.value("single_charts").toBool(thesisFigures.isEmpty())));
    } else if (kind == "series") {
      drawSeries(job, formats, size);
    } else if (kind == "pdf") {
      const QString html = field(job, "html");
      QFile in(html);
      require(in.open(QIODevice::ReadOnly), "armlab-figures: cannot read " + html.toStdString());
      const QString text = QString::fromUtf8(in.readAll());
      widgets::printHtmlToPdf(text, QFileInfo(html).absolutePath(), field(job, "out"), field(job, "title"),
                              QPageLayout::Portrait);
      std::cout << "wrote " << field(job, "out").toStdString() << '\n';
    } else {
      throw InputError("armlab-figures: unknown manifest job kind '" + kind.toStdString() + "' (scenario, series, pdf)");
    }
  }
  return exitCode;
}

}  // namespace armlab::figures
