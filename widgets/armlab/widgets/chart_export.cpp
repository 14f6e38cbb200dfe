#include "armlab/widgets/chart_export.hpp"

#include <QCoreApplication>
#include <QFileInfo>
#include <QResizeEvent>
#include <QGraphicsView>
#include <QImage>
#include <QLayout>
#include <QPainter>
#include <QPdfWriter>
#include <QSaveFile>
#include <QSvgGenerator>
#include <QWidget>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "armlab/widgets/phase_plot_chart.hpp"
#include "armlab/widgets/time_series_chart.hpp"

namespace armlab::widgets {

namespace {
[[noreturn]] void fail(const QString& path, const QString& why) {
  throw std::runtime_error(QStringLiteral("export %1: %2").arg(path, why).toStdString());
}

QString formatOf(const QString& path) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix != "png" && suffix != "svg" && suffix != "pdf")
    fail(path, "unknown format '." + suffix + "' (use .png, .svg or .pdf)");
  return suffix;
}

constexpr int kMaxSide = 16384;  ///< pixels: a larger PNG is a typo, and would need gigabytes

/// For the duration of an export: the print look (antialiasing, a time-series chart's thicker pens) and the size the
/// file is laid out at. Live charts draw aliased thin lines for speed. Restored when it goes.
class PrintSession {
 public:
  PrintSession(QWidget* view, QSize logical) : view_(view), size_(view->size()) {
    graphicsView_ = qobject_cast<QGraphicsView*>(view);
    timeSeries_ = qobject_cast<TimeSeriesChart*>(view);
    phasePlot_ = qobject_cast<PhasePlotChart*>(view);
    antialiased_ = graphicsView_ && graphicsView_->renderHints().testFlag(QPainter::Antialiasing);
    printLook_ = (timeSeries_ && timeSeries_->printLook()) || (phasePlot_ && phasePlot_->printLook());
    if (graphicsView_) graphicsView_->setRenderHint(QPainter::Antialiasing, true);
    if (timeSeries_) timeSeries_->setPrintLook(true);
    if (phasePlot_) phasePlot_->setPrintLook(true);
    // A view inside a layout (the chart area's cell under its signal picker) would be put back to its cell's size
    // by the layout request the resize posts: the parent's layout stands still for the export.
    if (QWidget* parent = view_->parentWidget(); parent && parent->layout() && parent->layout()->isEnabled()) {
      parentLayout_ = parent->layout();
      parentLayout_->setEnabled(false);
    }
    if (!logical.isEmpty() && logical != size_) resizeTo(logical);
    // Changes waiting for the next layout (an axis' new tick interval) are laid out before the file is drawn.
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
  }
  ~PrintSession() {
    if (view_->size() != size_) resizeTo(size_);
    if (parentLayout_) parentLayout_->setEnabled(true);
    if (timeSeries_) timeSeries_->setPrintLook(printLook_);
    if (phasePlot_) phasePlot_->setPrintLook(printLook_);
    if (graphicsView_) graphicsView_->setRenderHint(QPainter::Antialiasing, antialiased_);
  }
  PrintSession(const PrintSession&) = delete;
  PrintSession& operator=(const PrintSession&) = delete;

 private:
  // Resized in place and back before any event runs, so the screen never shows the export's layout. A hidden view
  // (another tab) gets its resize event only when shown or rendered; it is sent here so the chart lays out now.
  void resizeTo(QSize size) {
    view_->resize(size);
    if (view_->testAttribute(Qt::WA_PendingResizeEvent)) {
      QResizeEvent event(size, view_->size());
      QCoreApplication::sendEvent(view_, &event);
      view_->setAttribute(Qt::WA_PendingResizeEvent, false);
    }
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
  }
  QWidget* view_;
  QSize size_;
  QGraphicsView* graphicsView_ = nullptr;
  TimeSeriesChart* timeSeries_ = nullptr;
  PhasePlotChart* phasePlot_ = nullptr;
  QLayout* parentLayout_ = nullptr;
  bool antialiased_ = false, printLook_ = false;
};

/// Draws `view` laid out at `logical` into `target` (device coordinates of the painter, already scaled).
void drawView(QWidget* view, QSize logical, QPainter& painter, QPointF at) {
  PrintSession session(view, logical);
  painter.save();
  painter.translate(at);
  view->render(&painter, QPoint(), QRegion(), QWidget::DrawChildren);
  painter.restore();
}

QSize logicalSize(QWidget* view, const ExportOptions& options, const QString& path, bool png) {
  // Without a chosen size: the on-screen size, but at least a page's 800 × 500 px, so that a chart shown small (a
  // narrow window, six joints) still has room for its whole legend in the file.
  QSize size = options.size.isEmpty() ? view->size().expandedTo(QSize(800, 500)) : options.size;
  if (size.width() < 16 || size.height() < 16 || size.width() > kMaxSide || size.height() > kMaxSide)
    fail(path, QStringLiteral("size %1×%2 is outside 16…%3 pixels").arg(size.width()).arg(size.height()).arg(kMaxSide));
  if (!(options.dpi >= 24 && options.dpi <= 2400)) fail(path, QStringLiteral("resolution %1 dpi is outside 24…2400").arg(options.dpi));
  if (png) size = QSize(std::max(16, qRound(size.width() * 96.0 / options.dpi)), std::max(16, qRound(size.height() * 96.0 / options.dpi)));
  return size;
}

/// A PDF writer whose page is `size` CSS pixels (1/96 in) with no margins, and a painter mapping those pixels.
struct PdfPage {
  static void setup(QPdfWriter& writer, QSizeF size) {
    writer.setResolution(96);
    writer.setPageMargins(QMarginsF(0, 0, 0, 0));
    writer.setPageSize(QPageSize(QSizeF(size.width() * 72.0 / 96.0, size.height() * 72.0 / 96.0), QPageSize::Point));
  }
  static double scale(const QPdfWriter& writer, QSizeF size) {
    return std::min(writer.width() / size.width(), writer.height() / size.height());
  }
};

/// Writes through QSaveFile: `draw` paints on the device the format needs.
void writeFile(const QString& path, QSize pixelSize, double dpi, const std::function<void(QPainter&, QSizeF)>& draw,
               const QString& title = {}) {
  const QString format = formatOf(path);
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) fail(path, file.errorString());
  if (format == "png") {
    QImage image(pixelSize, QImage::Format_ARGB32_Premultiplied);
    if (image.isNull()) fail(path, "not enough memory for the image");
    image.fill(Qt::white);
    // Dots per metre, so that viewers and word processors place the picture at its intended size.
    const int dotsPerMetre = qRound(dpi / 0.0254);
    image.setDotsPerMeterX(dotsPerMetre);
    image.setDotsPerMeterY(dotsPerMetre);
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.scale(dpi / 96.0, dpi / 96.0);
    draw(painter, QSizeF(pixelSize) * (96.0 / dpi));
    painter.end();
    if (!image.save(&file, "PNG")) fail(path, "could not encode the PNG");
  } else if (format == "svg") {
    QSvgGenerator generator;
    generator.setOutputDevice(&file);
    generator.setSize(pixelSize);
    generator.setViewBox(QRect(QPoint(0, 0), pixelSize));
    generator.setTitle(title);
    QPainter painter;
    if (!painter.begin(&generator)) fail(path, "could not start the SVG painter");
    draw(painter, QSizeF(pixelSize));
    painter.end();
  } else {
    QPdfWriter writer(&file);
    writer.setTitle(title);
    writer.setCreator("ArmLab");
    PdfPage::setup(writer, pixelSize);
    QPainter painter;
    if (!painter.begin(&writer)) fail(path, "could not start the PDF painter");
    const double scale = PdfPage::scale(writer, pixelSize);
    painter.scale(scale, scale);
    draw(painter, QSizeF(pixelSize));
    painter.end();
  }
  if (!file.commit()) fail(path, file.errorString());
}
}  // namespace

QString fileStem(const QString& text) {
  QString out;
  for (const QChar c : text) {
    if (c.unicode() < 128 && c.isLetterOrNumber()) out += c.toLower();
    else if (!out.isEmpty() && !out.endsWith('-')) out += '-';
  }
  while (out.endsWith('-')) out.chop(1);
  return out.isEmpty() ? QStringLiteral("run") : out;
}

void exportWidget(QWidget* view, const QString& path, const ExportOptions& options) {
  const QString format = formatOf(path);
  const QSize logical = logicalSize(view, options, path, format == "png");
  const QSize pixels = format == "png" ? (options.size.isEmpty() ? view->size() : options.size) : logical;
  writeFile(path, pixels, format == "png" ? options.dpi : 96.0,
            [&](QPainter& painter, QSizeF) { drawView(view, logical, painter, {}); }, view->windowTitle());
}

void exportPdfPages(const QList<QWidget*>& views, const QString& path, const ExportOptions& options) {
  if (formatOf(path) != "pdf") fail(path, "several charts as pages need a .pdf file");
  if (views.isEmpty()) fail(path, "there is no chart to export");
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) fail(path, file.errorString());
  QPdfWriter writer(&file);
  writer.setCreator("ArmLab");
  writer.setTitle(QStringLiteral("ArmLab charts"));
  QPainter painter;
  for (int i = 0; i < views.size(); ++i) {
    const QSize logical = logicalSize(views[i], options, path, false);
    PdfPage::setup(writer, logical);
    if (i == 0 ? !painter.begin(&writer) : !writer.newPage()) fail(path, "could not start a PDF page");
    painter.resetTransform();
    const double scale = PdfPage::scale(writer, logical);
    painter.scale(scale, scale);
    drawView(views[i], logical, painter, {});
  }
  painter.end();
  if (!file.commit()) fail(path, file.errorString());
}

void exportGrid(const QList<QWidget*>& views, int columns, QSize cell, const QString& path, double dpi, QWidget* header) {
  const QString format = formatOf(path);
  if (views.isEmpty()) fail(path, "there is no chart to export");
  if (columns < 1) fail(path, "a grid needs at least one column");
  if (cell.width() < 16 || cell.height() < 16) fail(path, "the grid's cells are too small");
  const int rows = (static_cast<int>(views.size()) + columns - 1) / columns;
  const int width = cell.width() * std::min(columns, static_cast<int>(views.size()));
  // The header (a figure's shared legend) spans the grid's width at the height it needs there.
  const int headerHeight = header ? std::max(0, header->hasHeightForWidth() ? header->heightForWidth(width) : header->sizeHint().height()) : 0;
  const QSize logical(width, headerHeight + cell.height() * rows);
  const double scale = format == "png" ? dpi / 96.0 : 1.0;
  const QSize pixels(qRound(logical.width() * scale), qRound(logical.height() * scale));
  if (pixels.width() > kMaxSide || pixels.height() > kMaxSide)
    fail(path, QStringLiteral("the grid would be %1×%2 pixels (at most %3)").arg(pixels.width()).arg(pixels.height()).arg(kMaxSide));
  writeFile(path, pixels, format == "png" ? dpi : 96.0, [&](QPainter& painter, QSizeF) {
    if (headerHeight > 0) drawView(header, QSize(width, headerHeight), painter, {});
    for (int i = 0; i < views.size(); ++i)
      drawView(views[i], cell, painter, QPointF((i % columns) * cell.width(), headerHeight + (i / columns) * cell.height()));
  }, QStringLiteral("ArmLab charts"));
}

}  // namespace armlab::widgets
