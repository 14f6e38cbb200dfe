#pragma once
// Chart export to PNG, SVG and PDF (issue 3, item 4; issue 11, item 5). The series hold display-decimated points (at
// most ~2 per pixel column), so the vector formats stay small (stack-notes: one <polyline> per segment). Files are
// written through QSaveFile: a failed export never leaves a partial file.
//
// A chart is laid out again at the export's size before it is drawn (then put back), so a file gets the whole
// legend with every entry and its colour marker: the on-screen chart (~410×285) had no room for it and Qt Charts
// dropped entries. PNG files take a size in pixels and a resolution (the DPI scales text and lines, and is written
// into the file); SVG and PDF take the size in CSS pixels (1/96 in).
#include <QList>
#include <QSize>
#include <QString>

class QWidget;

namespace armlab::widgets {

struct ExportOptions {
  /// The picture's size: pixels for PNG, 1/96 in for SVG and PDF. Empty: the widget's size on screen.
  QSize size;
  /// PNG only: dots per inch. Text and lines scale with it (a 1600×1000 PNG at 192 dpi is laid out as an
  /// 800×500 chart drawn twice as fine).
  double dpi = 96.0;
};

/// The file name's stem from free text (a run's label, a chart's title): lower-case ASCII letters and digits, each
/// run of anything else one '-', e.g. "SMC (sat)" → "smc-sat", "Hybrid CTC-SMC #2" → "hybrid-ctc-smc-2".
QString fileStem(const QString& text);

/// Writes `view` (a chart view or any widget) to `path`; the format comes from the suffix (.png, .svg, .pdf).
/// Throws std::runtime_error naming the path and the problem (unknown suffix, bad size, unwritable folder).
void exportWidget(QWidget* view, const QString& path, const ExportOptions& options = {});

/// Every view as one page of one PDF, each page `options.size` (empty: each view's own size).
void exportPdfPages(const QList<QWidget*>& views, const QString& path, const ExportOptions& options = {});

/// The views as one figure: a grid of `columns` columns (row-major), each cell `cell` (1/96 in) and drawn at
/// `dpi`, written as PNG, SVG or PDF by the suffix. A `header` (e.g. a LegendStrip shared by the charts) is drawn
/// above the grid across its width, at its height for that width.
void exportGrid(const QList<QWidget*>& views, int columns, QSize cell, const QString& path, double dpi = 96.0,
                QWidget* header = nullptr);

}  // namespace armlab::widgets
