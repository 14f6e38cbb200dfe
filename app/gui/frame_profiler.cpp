#include "frame_profiler.hpp"

#include <QEvent>
#include <QWidget>

namespace armlab::gui {

namespace {
FrameProfiler* installedProfiler = nullptr;
}  // namespace

FrameProfiler::FrameProfiler() {
  clock_.start();
  current_.assign(kFixedParts, 0.0);
}

FrameProfiler::~FrameProfiler() { uninstall(); }

FrameProfiler* FrameProfiler::installed() { return installedProfiler; }

void FrameProfiler::install() { installedProfiler = this; }

void FrameProfiler::uninstall() {
  if (installedProfiler == this) installedProfiler = nullptr;
}

void FrameProfiler::registerWidget(QWidget* widget, const QString& name) {
  if (!widget) return;
  widgetParts_.insert(widget, static_cast<int>(widgetNames_.size()));
  widgetNames_.push_back(name);
  widgets_.emplace_back(widget);
  current_.assign(static_cast<std::size_t>(partCount()), 0.0);
}

QStringList FrameProfiler::partNames() const {
  QStringList names(widgetNames_.begin(), widgetNames_.end());
  names << "other_paint" << "backing_store_flush" << "layout" << "queued_calls" << "other_events";
  return names;
}

void FrameProfiler::beginFrame() {
  std::fill(current_.begin(), current_.end(), 0.0);
  inFrame_ = true;
}

std::vector<double> FrameProfiler::endFrame() {
  inFrame_ = false;
  return current_;
}

int FrameProfiler::partOf(QObject* receiver, QEvent* event) {
  switch (event->type()) {
    case QEvent::Paint: {
      if (!receiver->isWidgetType()) return fixedPartIndex(OtherPaint);
      for (const QWidget* w = static_cast<QWidget*>(receiver); w; w = w->parentWidget()) {
        const auto it = widgetParts_.constFind(w);
        // A registered pointer is only trusted while the widget lives (a freed address can be reused).
        if (it != widgetParts_.constEnd() && widgets_[static_cast<std::size_t>(*it)]) return *it;
      }
      return fixedPartIndex(OtherPaint);
    }
    case QEvent::UpdateRequest:
      return fixedPartIndex(receiver->isWidgetType() && static_cast<QWidget*>(receiver)->isWindow() ? BackingStoreFlush : OtherEvents);
    case QEvent::LayoutRequest:
    case QEvent::Resize:
    case QEvent::Move:
      return fixedPartIndex(Layout);
    case QEvent::MetaCall:
      return fixedPartIndex(QueuedCalls);
    default:
      return fixedPartIndex(OtherEvents);
  }
}

bool TimedApplication::notify(QObject* receiver, QEvent* event) {
  FrameProfiler* profiler = FrameProfiler::installed();
  if (!profiler) return QApplication::notify(receiver, event);
  return profiler->timed(receiver, event, [&] { return QApplication::notify(receiver, event); });
}

}  // namespace armlab::gui
