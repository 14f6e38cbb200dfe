#include "armlab/widgets/chart_export.hpp"

#include <QFileInfo>
#include <QGraphicsView>
#include <QImage>
#include <QPainter>
#include <QPdfWriter>
#include <QSaveFile>
#include <QSvgGenerator>
#include <QWidget>
#include <stdexcept>

#include "armlab/widgets/time_series_chart.hpp"

namespace armlab::widgets {

namespace {
[[noreturn]] void fail(const QString& path, const QString& why) {
  throw std::runtime_error(QStringLiteral("export %1: %2").arg(path, why).toStdString());
}
}  // namespace

void exportWidget(QWidget* view, const QString& path) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix != "png" && suffix != "svg" && suffix != "pdf")
    fail(path, "unknown format '." + suffix + "' (use .png, .svg or .pdf)");
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) fail(path, file.errorString());
  const QSize size = view->size();
  // Live charts draw aliased thin lines for speed; files get antialiasing (and a time-series chart its thicker
  // print pens).
  auto* graphicsView = qobject_cast<QGraphicsView*>(view);
  auto* timeSeries = qobject_cast<TimeSeriesChart*>(view);
  const bool antialiased = graphicsView && graphicsView->renderHints().testFlag(QPainter::Antialiasing);
  const bool printLook = timeSeries && timeSeries->printLook();
  if (graphicsView) graphicsView->setRenderHint(QPainter::Antialiasing, true);
  if (timeSeries) timeSeries->setPrintLook(true);
  struct Restore {
    QGraphicsView* view;
    bool on;
    TimeSeriesChart* chart;
    bool print;
    ~Restore() {
      if (chart) chart->setPrintLook(print);
      if (view) view->setRenderHint(QPainter::Antialiasing, on);
    }
  } restore{graphicsView, antialiased, timeSeries, printLook};
  if (suffix == "png") {
    const QImage image = view->grab().toImage();
    if (image.isNull() || !image.save(&file, "PNG")) fail(path, "could not encode the PNG");
  } else if (suffix == "svg") {
    QSvgGenerator generator;
    generator.setOutputDevice(&file);
    generator.setSize(size);
    generator.setViewBox(QRect(QPoint(0, 0), size));
    generator.setTitle(view->windowTitle());
    QPainter painter;
    if (!painter.begin(&generator)) fail(path, "could not start the SVG painter");
    view->render(&painter);
    painter.end();
  } else {
    QPdfWriter writer(&file);
    writer.setResolution(96);
    writer.setPageSize(QPageSize(QSizeF(size.width(), size.height()), QPageSize::Point));
    writer.setPageMargins(QMarginsF(0, 0, 0, 0));
    QPainter painter;
    if (!painter.begin(&writer)) fail(path, "could not start the PDF painter");
    const double scale = std::min(writer.width() / static_cast<double>(size.width()),
                                  writer.height() / static_cast<double>(size.height()));
    painter.scale(scale, scale);
    view->render(&painter);
    painter.end();
  }
  if (!file.commit()) fail(path, file.errorString());
}

}  // namespace armlab::widgets
