#include "armlab/widgets/report_pdf.hpp"

#include <QDir>
#include <QPageSize>
#include <QPdfWriter>
#include <QSaveFile>
#include <QTextDocument>
#include <QUrl>
#include <stdexcept>

namespace armlab::widgets {

void printHtmlToPdf(const QString& html, const QString& baseFolder, const QString& path, const QString& title,
                    QPageLayout::Orientation orientation) {
  QTextDocument document;
  document.setBaseUrl(QUrl::fromLocalFile(QDir(baseFolder).absolutePath() + "/"));
  document.setHtml(html);
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly))
    throw std::runtime_error("cannot write " + path.toStdString() + ": " + file.errorString().toStdString());
  QPdfWriter writer(&file);
  writer.setPageSize(QPageSize(QPageSize::A4));
  writer.setPageOrientation(orientation);
  writer.setPageMargins(QMarginsF(10, 10, 10, 10), QPageLayout::Millimeter);
  writer.setResolution(96);  // the HTML's pixel sizes (figure widths) are CSS pixels
  writer.setTitle(title);
  writer.setCreator("ArmLab");
  document.setPageSize(QSizeF(writer.width(), writer.height()));
  document.print(&writer);
  if (!file.commit())
    throw std::runtime_error("cannot write " + path.toStdString() + ": " + file.errorString().toStdString());
}

}  // namespace armlab::widgets
