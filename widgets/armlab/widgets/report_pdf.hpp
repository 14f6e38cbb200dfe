#pragma once
// HTML printed to PDF by Qt's rich-text engine (QTextDocument + QPdfWriter): the workbench's comparison report
// (app/gui/window_exports) and the replication report (armlab-figures --manifest, issue 14) share it. Images are
// loaded relative to `baseFolder`. Written through QSaveFile: a failed print leaves no partial file.
#include <QPageLayout>
#include <QString>

namespace armlab::widgets {

/// Prints `html` to `path` on A4 pages with 10 mm margins at 96 dpi (the HTML's pixel sizes are CSS pixels).
/// Throws std::runtime_error naming the path when it cannot be written.
void printHtmlToPdf(const QString& html, const QString& baseFolder, const QString& path, const QString& title,
                    QPageLayout::Orientation orientation = QPageLayout::Landscape);

}  // namespace armlab::widgets
