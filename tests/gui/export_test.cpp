// Exports that open everywhere (issue 11, item 5), checked with the programs a user opens them in: the MAT-file in
// scipy.io.loadmat and GNU Octave's load, the PDF's text layer (pdftotext) and its rendered page (pdftoppm), the
// report's Markdown table through a Markdown parser (Qt's md4c), file names per run.
#include <gtest/gtest.h>

#include <QChart>
#include <QChartView>
#include <QDir>
#include <QFileInfo>
#include <QImage>
#include <QProcess>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTextCursor>
#include <QTextDocument>
#include <QTextFrame>
#include <QTextTable>
#include <QValueAxis>
#include <cmath>
#include <cstdio>

#include "armlab/metrics/metrics.hpp"
#include "armlab/widgets/chart_export.hpp"
#include "armlab/widgets/time_series_chart.hpp"
#include "gui_test_support.hpp"
#include "ik_tab.hpp"
#include "lmi_tab.hpp"
#include "window_exports.hpp"

using armlab::gui::ChartQuantity;
using armlab::test::makeWindow;
using armlab::test::waitUntil;

namespace {

// Runs a program to its end; its exit code, with stdout and stderr in `output`.
int runProgram(const QString& program, const QStringList& arguments, QString& output) {
  QProcess process;
  process.setProcessChannelMode(QProcess::MergedChannels);
  process.start(program, arguments);
  if (!process.waitForStarted(10000)) {
    output = program + " did not start";
    return -1;
  }
  process.waitForFinished(120000);
  output = QString::fromUtf8(process.readAll());
  return process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1;
}

// A window that ran a comparison of three controllers to its end (2 s).
std::unique_ptr<armlab::gui::MainWindow> finishedComparison() {
  auto window = makeWindow();
  armlab::Scenario s = armlab::test::defaultScenario(2.0);
  s.controllers = {armlab::ControllerSpec{"ctc", "", {}}, armlab::ControllerSpec{"smc_sat", "", {}},
                   armlab::ControllerSpec{"hybrid", "", {}}};
  s.perturbations.disturbance.kind = "thesis_4_59";
  EXPECT_TRUE(window->setScenario(s));
  window->setSpeed(0.0);
  window->play();
  EXPECT_TRUE(waitUntil([&] { return window->latestTime() >= 2.0 - 1e-9 && !window->runner().playing(); }, 60000));
  QCoreApplication::processEvents();
  return window;
}

// Pixels near `colour` (each channel within `tolerance`) in rows [top, bottom) of the image.
int pixelsNear(const QImage& image, QColor colour, int top, int bottom, int tolerance = 40) {
  int n = 0;
  for (int y = std::max(0, top); y < std::min(image.height(), bottom); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QColor p = image.pixelColor(x, y);
      if (std::abs(p.red() - colour.red()) < tolerance && std::abs(p.green() - colour.green()) < tolerance &&
          std::abs(p.blue() - colour.blue()) < tolerance)
        ++n;
    }
  return n;
}

// A temporary folder; kept (its path printed) when ARMLAB_KEEP_EXPORTS is set, to open the files by hand.
struct ExportDir : QTemporaryDir {
  ExportDir() {
    if (qEnvironmentVariableIsSet("ARMLAB_KEEP_EXPORTS")) {
      setAutoRemove(false);
      std::printf("exports kept in %s\n", qPrintable(path()));
    }
  }
};

}  // namespace

// scipy.io.loadmat and Octave's load both read the MAT-file, and the numbers are the recording's. The column-name
// text used to declare a character per UTF-8 byte ("N·m"), which scipy refused.
TEST(Exports, MatFileLoadsInScipyAndOctave) {
  auto window = finishedComparison();
  ExportDir dir;
  const QString mat = dir.filePath("run.mat");
  ASSERT_TRUE(window->exportMat(mat)) << window->lastError().toStdString();
  const std::vector<armlab::Recording> recordings = window->runner().copyRecordings();
  ASSERT_EQ(recordings.size(), 3u);
  const armlab::Recording& smc = recordings[1];
  const int tau2 = smc.torqueColumn(1);
  const double lastTau = smc.column(tau2).values.back();
  const std::size_t rows = smc.rowCount();

  const QString python = QStandardPaths::findExecutable("python3", {"/usr/bin"});
  ASSERT_FALSE(python.isEmpty()) << "/usr/bin/python3 with python3-scipy is needed (scripts/setup.sh)";
  QString output;
  const QString script = QStringLiteral(
      "import sys, scipy.io\n"
      "d = scipy.io.loadmat(sys.argv[1])\n"
      "v = d['SMC_sat_tau2'].ravel()\n"
      "assert v.size == %1, v.size\n"
      "assert abs(v[-1] - (%2)) <= 1e-12 * max(1, abs(v[-1])), (v[-1], %2)\n"
      "cols = [str(c[0][0]) for c in d['SMC_sat_columns']]\n"
      "assert 'tau2 [N\\u00b7m]' in cols, cols\n"
      "assert d['Hybrid_CTC_SMC_q1'].size == %1\n"
      "print('scipy ok', len(cols), 'columns')\n").arg(rows).arg(lastTau, 0, 'g', 17);
  ASSERT_EQ(runProgram(python, {"-c", script, mat}, output), 0) << output.toStdString();
  EXPECT_TRUE(output.contains("scipy ok")) << output.toStdString();

  const QString octave = QStandardPaths::findExecutable("octave-cli");
  ASSERT_FALSE(octave.isEmpty()) << "GNU Octave is needed (scripts/setup.sh installs octave)";
  const QString program = QStringLiteral(
      "s = load('%1'); v = s.SMC_sat_tau2;"
      "assert(numel(v) == %2); assert(abs(v(end) - (%3)) <= 1e-12 * max(1, abs(v(end))));"
      "c = s.SMC_sat_columns; assert(iscellstr(c)); assert(any(strcmp(c, 'tau2 [N·m]')));"
      "printf('octave ok %%d columns\\n', numel(c));").arg(mat).arg(rows).arg(lastTau, 0, 'g', 17);
  ASSERT_EQ(runProgram(octave, {"--no-gui", "--quiet", "--no-window-system", "--eval", program}, output), 0) << output.toStdString();
  EXPECT_TRUE(output.contains("octave ok")) << output.toStdString();
}

// The PDF of a comparison's chart has the whole legend: every controller's name in the text layer (pdftotext) and
// its colour marker on the rendered page (pdftoppm), below the plot. It used to keep only the first entry.
TEST(Exports, PdfHasTheFullLegendInTextAndOnThePage) {
  auto window = finishedComparison();
  ExportDir dir;
  const QString pdf = dir.filePath("position.pdf");
  ASSERT_TRUE(window->exportChart(ChartQuantity::Position, 0, pdf)) << window->lastError().toStdString();
  armlab::widgets::TimeSeriesChart* chart = window->chart(ChartQuantity::Position, 0);
  QString text;
  ASSERT_EQ(runProgram("pdftotext", {"-layout", pdf, "-"}, text), 0) << text.toStdString();
  for (int i = 0; i < chart->seriesCount(); ++i)
    EXPECT_TRUE(text.contains(chart->series(i)->name())) << chart->series(i)->name().toStdString() << " not in:\n" << text.toStdString();
  QString log;
  ASSERT_EQ(runProgram("pdftoppm", {"-png", "-r", "96", "-singlefile", pdf, dir.filePath("page")}, log), 0) << log.toStdString();
  const QImage page(dir.filePath("page.png"));
  ASSERT_FALSE(page.isNull());
  // The legend sits below the time axis: the bottom eighth of the page holds each series' marker colour.
  const int top = page.height() * 7 / 8;
  for (int i = 0; i < chart->seriesCount(); ++i) {
    const QColor colour = chart->series(i)->pen().color();
    EXPECT_GT(pixelsNear(page, colour, top, page.height()), 20) << chart->series(i)->name().toStdString() << " has no marker";
  }
}

// PNG at the size and resolution asked for (it came out at the on-screen size), written with that DPI.
TEST(Exports, PngTakesTheChosenSizeAndResolution) {
  auto window = makeWindow();
  ExportDir dir;
  const QString png = dir.filePath("torque.png");
  armlab::widgets::TimeSeriesChart* chart = window->chart(ChartQuantity::Torque, 0);
  const QSize onScreen = chart->size();
  ASSERT_TRUE(window->exportChart(ChartQuantity::Torque, 0, png, {QSize(1600, 1000), 192.0})) << window->lastError().toStdString();
  const QImage image(png);
  EXPECT_EQ(image.size(), QSize(1600, 1000));
  EXPECT_NEAR(image.dotsPerMeterX() * 0.0254, 192.0, 0.5);
  EXPECT_EQ(chart->size(), onScreen) << "the chart on screen kept the export's size";
  EXPECT_FALSE(window->exportChart(ChartQuantity::Torque, 0, dir.filePath("huge.png"), {QSize(100000, 10), 96.0}));
  EXPECT_TRUE(window->lastError().contains("size")) << window->lastError().toStdString();
  EXPECT_FALSE(QFileInfo::exists(dir.filePath("huge.png")));
}

// Every chart of the window, the IK and LMI tabs' too, is exportable; "all charts" is one PDF with a page each,
// and one figure grid.
TEST(Exports, AllChartsAsOnePdfAndOneFigureIncludingIkAndLmi) {
  auto window = finishedComparison();
  const std::vector<armlab::gui::ExportableChart> charts = window->exportableCharts();
  // 3 quantities × 2 joints, IK joint and task-error, LMI γ, sweeps, tuning convergence
  EXPECT_EQ(charts.size(), 6u + 2u + 1u + 3u + 1u);
  EXPECT_EQ(static_cast<int>(window->findChildren<QChartView*>().size()), static_cast<int>(charts.size()) + 1)
      << "a chart view besides the IAE bars is not exportable";
  ExportDir dir;
  for (const auto& chart : charts) {
    const QString path = dir.filePath(chart.stem + ".svg");
    EXPECT_TRUE(window->exports().exportChart(chart.view, path)) << chart.stem.toStdString();
    EXPECT_GT(QFileInfo(path).size(), 1000) << chart.stem.toStdString();
  }
  const QString all = dir.filePath("all.pdf");
  ASSERT_TRUE(window->exports().exportAllChartsPdf(all)) << window->lastError().toStdString();
  QString info;
  ASSERT_EQ(runProgram("pdfinfo", {all}, info), 0) << info.toStdString();
  EXPECT_TRUE(info.contains(QRegularExpression(QStringLiteral("Pages:\\s+%1\\b").arg(charts.size())))) << info.toStdString();
  QString text;
  ASSERT_EQ(runProgram("pdftotext", {all, "-"}, text), 0);
  for (const auto& chart : charts) {
    const QString title = qobject_cast<QChartView*>(chart.view)->chart()->title();
    EXPECT_TRUE(text.contains(title.left(12))) << title.toStdString();
  }
  const QString grid = dir.filePath("figure.png");
  ASSERT_TRUE(window->exports().exportChartGrid(grid, 96.0, "dynamics")) << window->lastError().toStdString();
  const QImage image(grid);
  EXPECT_EQ(image.size(), QSize(2 * 560, 3 * 360)) << "two joints across, three quantities down";
}

// File names from run labels: no "recording_SMC__sat_.csv"; one distinct file per run, also for two runs of a kind.
TEST(Exports, FileNamesPerRunAreCleanAndDistinct) {
  EXPECT_EQ(armlab::widgets::fileStem("SMC (sat)"), "smc-sat");
  EXPECT_EQ(armlab::widgets::fileStem("Hybrid CTC-SMC #2"), "hybrid-ctc-smc-2");
  EXPECT_EQ(armlab::widgets::fileStem("θ̂ ·"), "run");
  const QStringList paths = armlab::gui::WindowExports::perRunPaths("/tmp/x/recording.csv", {"SMC (sat)", "SMC (sat)", "CTC"});
  EXPECT_EQ(paths, QStringList({"/tmp/x/recording_smc-sat.csv", "/tmp/x/recording_smc-sat-2.csv", "/tmp/x/recording_ctc.csv"}));
  EXPECT_EQ(armlab::gui::WindowExports::perRunPaths("/tmp/x/one.csv", {"SMC (sat)"}), QStringList{"/tmp/x/one.csv"});
}

// The report describes the run (the controllers compared, the disturbance), its Markdown table parses into one
// row per run and joint with a cell per column (the "max |e|" header split it), and the HTML and PDF hold the
// figures.
TEST(Exports, ReportDescribesTheRunAndItsTableParses) {
  auto window = finishedComparison();
  ExportDir dir;
  ASSERT_TRUE(window->writeReport(dir.path())) << window->lastError().toStdString();
  const QString markdown = QString::fromUtf8(armlab::test::readAll(dir.filePath("report.md")));
  const QString title = markdown.section('\n', 0, 0);
  EXPECT_TRUE(title.contains("CTC") && title.contains("SMC") && title.contains("Hybrid")) << title.toStdString();
  EXPECT_TRUE(markdown.contains("5 sin 3t")) << "the disturbance run is not described";
  EXPECT_FALSE(title.contains(QString::fromStdString(armlab::Scenario().name))) << title.toStdString();

  QTextDocument document;
  document.setMarkdown(markdown);
  QTextTable* table = nullptr;
  for (QTextFrame* frame : document.rootFrame()->childFrames())
    if ((table = qobject_cast<QTextTable*>(frame))) break;
  ASSERT_NE(table, nullptr) << "no table in report.md";
  const int columns = 2 + static_cast<int>(armlab::metricDescriptors().size());
  EXPECT_EQ(table->columns(), columns);
  EXPECT_EQ(table->rows(), 1 + 3 * 2);
  const auto cell = [&](int r, int c) {
    QTextCursor cursor = table->cellAt(r, c).firstCursorPosition();
    cursor.setPosition(table->cellAt(r, c).lastCursorPosition().position(), QTextCursor::KeepAnchor);
    return cursor.selectedText();
  };
  bool maxE = false;
  for (int c = 0; c < columns; ++c) maxE = maxE || cell(0, c).contains("max |e|");
  EXPECT_TRUE(maxE) << "the header lost 'max |e|'";
  EXPECT_EQ(cell(3, 0), "SMC (sat)");
  bool ok = false;
  cell(1, 2).toDouble(&ok);
  EXPECT_TRUE(ok) << cell(1, 2).toStdString();

  const QString html = QString::fromUtf8(armlab::test::readAll(dir.filePath("report.html")));
  for (const char* figure : {"position_q1.png", "torque_q2.png"}) {
    EXPECT_TRUE(html.contains(figure)) << figure;
    EXPECT_TRUE(QFileInfo::exists(dir.filePath(figure))) << figure;
  }
  EXPECT_TRUE(QFileInfo::exists(dir.filePath("run_smc-sat.csv")));
  QString text;
  ASSERT_EQ(runProgram("pdftotext", {dir.filePath("report.pdf"), "-"}, text), 0) << text.toStdString();
  EXPECT_TRUE(text.contains("Hybrid CTC-SMC")) << text.left(400).toStdString();
}
