#include "armlab/widgets/legend_strip.hpp"

#include <QFontMetrics>
#include <QPainter>
#include <QPen>
#include <algorithm>

namespace armlab::widgets {

namespace {
constexpr int kMargin = 6;      ///< px around the strip
constexpr int kSwatch = 22;     ///< px of line before each label: long enough to show a dash
constexpr int kGap = 5;         ///< px between swatch and label
constexpr int kSpacing = 16;    ///< px between entries on a line
}  // namespace

LegendStrip::LegendStrip(std::vector<SeriesStyle> entries, QWidget* parent) : QWidget(parent) {
  for (SeriesStyle& entry : entries)
    if (entry.inLegend) entries_.push_back(std::move(entry));
  // A pixel size, not a point size: the strip is laid out before it is drawn, and a point size would be measured
  // at the screen's DPI but drawn at the file's (the labels came out wider than their boxes and were elided).
  QFont small = font();
  small.setPixelSize(11);
  setFont(small);
  QSizePolicy policy(QSizePolicy::Preferred, QSizePolicy::Fixed);
  policy.setHeightForWidth(true);
  setSizePolicy(policy);
}

int LegendStrip::entryCount() const { return static_cast<int>(entries_.size()); }

int LegendStrip::entryWidth(const SeriesStyle& entry) const {
  return kSwatch + kGap + QFontMetrics(font()).horizontalAdvance(entry.name);
}

std::vector<LegendStrip::Placed> LegendStrip::layout(int width) const {
  std::vector<Placed> placed;
  const int lineHeight = QFontMetrics(font()).height() + 4;
  const int usable = std::max(1, width - 2 * kMargin);
  int x = kMargin, y = kMargin;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const int w = std::min(entryWidth(entries_[i]), usable);
    if (x > kMargin && x + w > kMargin + usable) x = kMargin, y += lineHeight;  // wrap: the entry starts a line
    placed.push_back({static_cast<int>(i), QRect(x, y, w, lineHeight)});
    x += w + kSpacing;
  }
  return placed;
}

int LegendStrip::lineCount(int width) const {
  const std::vector<Placed> placed = layout(width);
  if (placed.empty()) return 0;
  int lines = 1;
  for (std::size_t i = 1; i < placed.size(); ++i) lines += placed[i].box.top() != placed[i - 1].box.top();
  return lines;
}

int LegendStrip::heightForWidth(int width) const {
  const std::vector<Placed> placed = layout(width);
  return placed.empty() ? 0 : placed.back().box.bottom() + 1 + kMargin;
}

QSize LegendStrip::sizeHint() const {
  int total = 2 * kMargin;
  for (const SeriesStyle& entry : entries_) total += entryWidth(entry) + kSpacing;
  const int width = std::min(total, 800);
  return {width, heightForWidth(width)};
}

void LegendStrip::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.fillRect(rect(), Qt::white);
  const QFontMetrics metrics(font());
  for (const Placed& p : layout(width())) {
    const SeriesStyle& entry = entries_[static_cast<std::size_t>(p.entry)];
    // The swatch is drawn as the curve is in the exported charts: the same colour, width and dash.
    QPen pen(entry.colour, entry.dashed ? 1.4 : 1.8);
    if (entry.dashed) pen.setStyle(Qt::DashLine);
    painter.setPen(pen);
    const int midY = p.box.center().y();
    painter.drawLine(QPointF(p.box.left(), midY), QPointF(p.box.left() + kSwatch, midY));
    painter.setPen(palette().color(QPalette::WindowText));
    const QRect text(p.box.left() + kSwatch + kGap, p.box.top(), p.box.width() - kSwatch - kGap, p.box.height());
    const bool fits = metrics.horizontalAdvance(entry.name) <= text.width();
    painter.drawText(text, Qt::AlignLeft | Qt::AlignVCenter | (fits ? Qt::TextDontClip : 0),
                     fits ? entry.name : metrics.elidedText(entry.name, Qt::ElideRight, text.width()));
  }
}

}  // namespace armlab::widgets
