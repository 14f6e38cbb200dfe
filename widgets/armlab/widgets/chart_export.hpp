#pragma once
// Chart export to PNG, SVG and PDF (issue 3, item 4). The series hold display-decimated points (at most ~2 per
// pixel column), so the vector formats stay small (stack-notes: one <polyline> per segment). Files are written
// through QSaveFile: a failed export never leaves a partial file.
#include <QString>

class QWidget;

namespace armlab::widgets {

/// Writes `view` (a chart view or any widget) to `path`; the format comes from the suffix (.png, .svg, .pdf).
/// Throws std::runtime_error naming the path and the problem (unknown suffix, unwritable folder).
void exportWidget(QWidget* view, const QString& path);

}  // namespace armlab::widgets
