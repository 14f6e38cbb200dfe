// armlab-figures (SCENARIO.json | --preset NAME) --out DIR [--format svg,pdf,png] [--width W] [--height H] [--dpi D]
// Runs every controller of the scenario (the same seed gives the same numbers bit for bit) and writes the
// workbench's dynamics charts, per joint position (with the desired, dashed), tracking error and torque, as
// <quantity>_q<j>.<format> in DIR, plus charts.pdf with one chart per page. Drawn offscreen by the workbench's own
// TimeSeriesChart and export code; each file is written to a temporary file and renamed.
// Exit codes as armlab-cli: 0 ok, 2 bad input, 3 a run diverged or failed (its charts are still drawn up to the stop).
#include <QApplication>
#include <QDir>
#include <QFileInfo>
#include <array>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "armlab/scenario/presets.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/util/error.hpp"
#include "armlab/widgets/chart_export.hpp"
#include "armlab/widgets/chart_style.hpp"
#include "armlab/widgets/decimation.hpp"
#include "armlab/widgets/legend_strip.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "figures.hpp"

namespace {

constexpr const char* kUsage =
    "usage: armlab-figures (SCENARIO.json | --preset NAME) --out DIR [--format svg,pdf,png] [--width W] [--height H]\n"
    "                      [--dpi D]\n"
    "       armlab-figures --manifest FILE   (the jobs of 'armlab-cli replicate': scenario charts, IK series from\n"
    "                      a CSV, and an HTML report printed to PDF; docs/replication.md)\n"
    "  --out DIR      folder for <quantity>_q<joint>.<format> and charts.pdf (one chart per page); created if missing\n"
    "  --format LIST  any of svg, pdf, png (default: all three)\n"
    "  --width W, --height H   chart size in pixels (PNG) or 1/96 in (SVG, PDF); default 800 × 500\n"
    "  --dpi D        PNG resolution (default 96); text and lines scale with it\n"
    "exit codes: 0 ok, 2 bad input, 3 a run diverged or failed (its charts are drawn up to the stop)\n";

struct Options {
  std::string scenarioPath, preset, outDir, manifest;
  QStringList formats{"svg", "pdf", "png"};
  int width = 800, height = 500;
  double dpi = 96.0;
};

double number(const std::string& option, const std::string& text) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value)) return value;
  } catch (const std::exception&) {
  }
  throw armlab::InputError("armlab-figures: " + option + " expects a number, got '" + text + "'");
}

Options parse(const std::vector<std::string>& args) {
  Options options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> std::string {
      armlab::require(i + 1 < args.size(), "armlab-figures: option " + a + " needs a value");
      return args[++i];
    };
    if (a == "--out") options.outDir = value();
    else if (a == "--preset") options.preset = value();
    else if (a == "--manifest") options.manifest = value();
    else if (a == "--format") options.formats = QString::fromStdString(value()).toLower().split(',', Qt::SkipEmptyParts);
    else if (a == "--width") options.width = static_cast<int>(number(a, value()));
    else if (a == "--height") options.height = static_cast<int>(number(a, value()));
    else if (a == "--dpi") options.dpi = number(a, value());
    else if (!a.empty() && a[0] == '-') throw armlab::InputError("armlab-figures: unknown option " + a);
    else {
      armlab::require(options.scenarioPath.empty(), "armlab-figures: only one scenario file may be given (got " + a + ")");
      options.scenarioPath = a;
    }
  }
  if (!options.manifest.empty()) {
    armlab::require(options.scenarioPath.empty() && options.preset.empty() && options.outDir.empty(),
                    "armlab-figures: --manifest takes no scenario, preset or --out");
    return options;
  }
  armlab::require(options.scenarioPath.empty() != options.preset.empty(), "armlab-figures: give exactly one of SCENARIO.json or --preset NAME");
  armlab::require(!options.outDir.empty(), "armlab-figures: missing --out DIR");
  armlab::require(!options.formats.isEmpty(), "armlab-figures: --format needs at least one of svg, pdf, png");
  for (const QString& f : options.formats)
    armlab::require(f == "svg" || f == "pdf" || f == "png", "armlab-figures: --format: unknown format '" + f.toStdString() + "' (svg, pdf, png)");
  armlab::require(options.width >= 64 && options.width <= 16384 && options.height >= 64 && options.height <= 16384,
                  "armlab-figures: --width and --height must be 64…16384");
  armlab::require(options.dpi >= 24 && options.dpi <= 2400, "armlab-figures: --dpi must be 24…2400");
  return options;
}

// One quantity of the workbench's charts: the recording column for joint j and how it is named.
struct Quantity {
  const char* stem;
  const char* title;
  const char* symbol;
  int (armlab::Recording::*column)(int) const;
};
const Quantity kQuantities[] = {
    {"position", "Joint %1 position", "q", &armlab::Recording::positionColumn},
    {"error", "Joint %1 tracking error e = q_d − q", "e", &armlab::Recording::errorColumn},
    {"torque", "Joint %1 torque", "τ", &armlab::Recording::torqueColumn},
};

QList<QPointF> curve(const armlab::Recording& recording, int column, int columns) {
  const auto& t = recording.column(armlab::Recording::kTime).values;
  const auto& v = recording.column(column).values;
  const armlab::widgets::SampleView samples{t.data(), v.data(), v.data(), t.size()};
  return armlab::widgets::decimateMinMax(samples, t.empty() ? 0.0 : t.front(), t.empty() ? 1.0 : t.back(), columns);
}

}  // namespace

namespace armlab::figures {

int drawScenarioCharts(const armlab::Scenario& scenario, const QString& outDir, const QStringList& formats, QSize size,
                       double dpi, bool allPagesPdf, const QStringList& thesisFigures, bool singleCharts) {
  std::vector<armlab::RunResult> runs;
  int exitCode = 0;
  for (std::size_t c = 0; c < scenario.controllers.size(); ++c) {
    runs.push_back(armlab::runScenario(scenario, static_cast<int>(c)));
    if (runs.back().status != armlab::SimulationStatus::Finished) {
      std::cerr << "armlab-figures: " << runs.back().label << ": " << runs.back().message << '\n';
      exitCode = 3;
    }
  }
  const QDir out(outDir);
  if (!out.exists() && !QDir().mkpath(out.path())) throw std::runtime_error("armlab-figures: cannot create " + outDir.toStdString());
  const armlab::Recording& first = runs.front().recording;
  double tEnd = 0;
  for (const auto& r : runs)
    if (r.recording.rowCount() > 0) tEnd = std::max(tEnd, r.recording.column(armlab::Recording::kTime).values.back());
  std::vector<std::unique_ptr<armlab::widgets::TimeSeriesChart>> charts;
  std::vector<armlab::widgets::SeriesStyle> legendEntries;  // every run and the desired: the stacked figures' legend
  QStringList stems;
  for (const Quantity& quantity : kQuantities)
    for (int j = 0; j < first.dof(); ++j) {
      const int column = (first.*quantity.column)(j);
      const QString unit = QString::fromStdString(first.column(column).unit);
      auto chart = std::make_unique<armlab::widgets::TimeSeriesChart>(
          QString::fromUtf8(quantity.title).arg(j + 1), QStringLiteral("%1%2 [%3]").arg(QString::fromUtf8(quantity.symbol)).arg(j + 1).arg(unit));
      chart->resize(size * (96.0 / dpi));
      std::vector<armlab::widgets::SeriesStyle> styles;
      std::map<std::string, int> seen;
      for (std::size_t c = 0; c < runs.size(); ++c) {
        const std::string& kind = scenario.controllers[c].kind;
        // A kind's second (fourth…) run is dashed as well as darker: two shades of one hue alone were hard to tell
        // apart in print (the two hybrids of §4.14).
        const int occurrence = seen[kind]++;
        styles.push_back({QString::fromStdString(runs[c].label), armlab::widgets::controllerColour(kind, occurrence), occurrence % 2 == 1, true});
      }
      const bool withDesired = quantity.column == &armlab::Recording::positionColumn;
      if (withDesired) styles.push_back({QStringLiteral("desired"), armlab::widgets::desiredColour(), true, true});
      chart->setSeries(styles);
      if (withDesired) legendEntries = styles;
      chart->setFollowing(false);
      chart->setTimeRange(0.0, std::max(tEnd, 1e-3));
      const int columns = std::max(64, size.width());
      for (std::size_t c = 0; c < runs.size(); ++c) chart->setPoints(static_cast<int>(c), curve(runs[c].recording, (runs[c].recording.*quantity.column)(j), columns));
      if (withDesired) chart->setPoints(static_cast<int>(runs.size()), curve(first, first.desiredPositionColumn(j), columns));
      chart->fitValueAxisToVisible();  // tight, robust (a first-instant spike is left off, with a note)
      stems << QStringLiteral("%1_q%2").arg(QString::fromUtf8(quantity.stem)).arg(j + 1);
      charts.push_back(std::move(chart));
    }
  QList<QWidget*> views;
  for (std::size_t i = 0; i < charts.size(); ++i) {
    views << charts[i].get();
    for (const QString& format : singleCharts ? formats : QStringList{}) {
      const QString path = out.filePath(stems[static_cast<int>(i)] + "." + format);
      armlab::widgets::exportWidget(charts[i].get(), path, {size, format == "png" ? dpi : 96.0});
      std::cout << "wrote " << path.toStdString() << '\n';
    }
  }
  // The thesis's layout: one figure per link with its position, error and torque stacked (e.g. Figure 4.1, link 1).
  // The three charts share one legend above them, wrapped so every label is whole (Qt Charts elides one line).
  const int dof = first.dof();
  armlab::widgets::LegendStrip legend(legendEntries);
  for (int j = 0; j < std::min(dof, static_cast<int>(thesisFigures.size())); ++j) {
    const std::array<armlab::widgets::TimeSeriesChart*, 3> stacked{charts[j].get(), charts[dof + j].get(), charts[2 * dof + j].get()};
    const QList<QWidget*> link(stacked.begin(), stacked.end());
    for (auto* chart : stacked) chart->chart()->legend()->hide();
    for (const QString& format : formats) {
      const QString path = out.filePath(QStringLiteral("figure_%1.%2").arg(QString(thesisFigures[j]).replace('.', '_'), format));
      armlab::widgets::exportGrid(link, 1, QSize(size.width(), size.height() * 4 / 5), path, format == "png" ? dpi : 96.0, &legend);
      std::cout << "wrote " << path.toStdString() << '\n';
    }
    for (auto* chart : stacked) chart->chart()->legend()->show();
  }
  if (allPagesPdf) {
    armlab::widgets::exportPdfPages(views, out.filePath("charts.pdf"), {QSize(800, 500), 96.0});
    std::cout << "wrote " << out.filePath("charts.pdf").toStdString() << '\n';
  }
  return exitCode;
}

}  // namespace armlab::figures

namespace {

int run(const Options& options) {
  const armlab::Scenario scenario = options.preset.empty() ? armlab::loadScenario(options.scenarioPath) : armlab::loadPreset(options.preset);
  return armlab::figures::drawScenarioCharts(scenario, QString::fromStdString(options.outDir), options.formats,
                                             QSize(options.width, options.height), options.dpi, true, {}, true);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const std::string& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
  Options options;
  try {
    options = parse(args);
  } catch (const armlab::InputError& error) {
    std::cerr << error.what() << '\n' << kUsage;
    return 2;
  }
  // Headless by design: the offscreen platform needs no display and no OpenGL.
  qputenv("QT_QPA_PLATFORM", "offscreen");
  int qtArgc = 1;
  QApplication app(qtArgc, argv);
  try {
    return options.manifest.empty() ? run(options) : armlab::figures::runManifest(options.manifest);
  } catch (const armlab::InputError& error) {
    std::cerr << error.what() << '\n';
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "armlab-figures: " << error.what() << '\n';
    return 1;
  }
}
