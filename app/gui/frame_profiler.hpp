#pragma once
// Benchmark mode only: where a frame's paint time goes. The application's notify() (TimedApplication, main.cpp)
// hands every delivered event to the installed FrameProfiler, which times it and charges its own time (its
// duration minus that of the events delivered inside it) to a part of the window: a registered widget's paint
// (the widget or any of its children: a chart view's viewport counts for the chart), the backing-store sync and
// flush to the display (a top-level UpdateRequest apart from the paints inside it), layout, queued calls (the
// chart scenes process their changes there), or other events. Parts are summed per frame between
// beginFrame()/endFrame(); without an installed profiler notify() costs one pointer test.
#include <QApplication>
#include <QElapsedTimer>
#include <QHash>
#include <QPointer>
#include <QString>
#include <QStringList>
#include <vector>

class QWidget;

namespace armlab::gui {

class FrameProfiler {
 public:
  /// The parts that are not a registered widget's paint, in the order they follow the widget parts.
  enum FixedPart { OtherPaint = 0, BackingStoreFlush, Layout, QueuedCalls, OtherEvents, kFixedParts };

  FrameProfiler();
  ~FrameProfiler();
  FrameProfiler(const FrameProfiler&) = delete;
  FrameProfiler& operator=(const FrameProfiler&) = delete;

  /// The profiler TimedApplication reports to (nullptr: none, the default).
  static FrameProfiler* installed();
  void install();
  void uninstall();

  /// Paints of `widget` and its children are charged to the part `name` (the innermost registered ancestor wins).
  void registerWidget(QWidget* widget, const QString& name);
  /// Every part's name: the registered widgets in registration order, then the fixed parts.
  QStringList partNames() const;
  int partCount() const { return static_cast<int>(widgetNames_.size()) + kFixedParts; }
  int fixedPartIndex(FixedPart part) const { return static_cast<int>(widgetNames_.size()) + part; }

  /// Events delivered between these two calls are charged to the frame.
  void beginFrame();
  /// Milliseconds per part (partNames() order) since beginFrame().
  std::vector<double> endFrame();

  /// Delivers `event` through `deliver` (the base class's notify), timed when a frame is open.
  template <typename Deliver>
  bool timed(QObject* receiver, QEvent* event, Deliver&& deliver) {
    if (!inFrame_) return deliver();
    const int part = partOf(receiver, event);
    const qint64 start = clock_.nsecsElapsed();
    childNanoseconds_.push_back(0);
    const bool result = deliver();
    const qint64 elapsed = clock_.nsecsElapsed() - start;
    const qint64 children = childNanoseconds_.back();
    childNanoseconds_.pop_back();
    if (!childNanoseconds_.empty()) childNanoseconds_.back() += elapsed;
    if (part >= 0 && inFrame_) current_[static_cast<std::size_t>(part)] += static_cast<double>(elapsed - children) * 1e-6;
    return result;
  }

 private:
  /// The part an event is charged to (-1: not timed, e.g. the deferred delete of a widget being profiled).
  int partOf(QObject* receiver, QEvent* event);

  std::vector<QString> widgetNames_;
  QHash<const QWidget*, int> widgetParts_;
  std::vector<QPointer<QWidget>> widgets_;
  std::vector<double> current_;
  std::vector<qint64> childNanoseconds_;  ///< per open event: the time of the events delivered inside it
  QElapsedTimer clock_;
  bool inFrame_ = false;
};

/// The workbench's QApplication: reports every event to the installed FrameProfiler (benchmark mode).
class TimedApplication : public QApplication {
 public:
  using QApplication::QApplication;
  bool notify(QObject* receiver, QEvent* event) override;
};

}  // namespace armlab::gui
