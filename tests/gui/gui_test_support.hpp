#pragma once
// Helpers shared by the window, chart and export tests (armlab_window_tests): the offscreen application, waiting on a
// condition while events run, a window built for tests, and a census of live QObjects by type (issue 18).
#include <QApplication>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QObject>
#include <functional>
#include <memory>
#include <mutex>
#include <unordered_set>

#include "armlab/scenario/scenario.hpp"
#include "main_window.hpp"

namespace armlab::test {

inline QApplication& application() {
  // Widget tests run headless (style.md §7) unless the caller chose a platform.
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "armlab_window_tests";
  static char* argv[] = {name, nullptr};
  // Never destroyed: a static QApplication torn down after Qt's own statics crashes at exit.
  static QApplication* app = new QApplication(argc, argv);
  return *app;
}

// Processes events until `done` holds (QTRY_VERIFY style, no fixed sleeps); false on timeout. The timeout is a
// safety net against a hang, never the measure of a test: conditions wait for events, not for wall time.
inline bool waitUntil(const std::function<bool()>& done, int timeoutMs = 10000) {
  QElapsedTimer clock;
  clock.start();
  while (!done()) {
    if (clock.elapsed() > timeoutMs) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
  }
  return true;
}

// with3dView: the view without OpenGL under offscreen (no render thread), enough for picking, which needs the
// camera only. Off by default: the offscreen platform has no OpenGL (stack-notes).
inline std::unique_ptr<gui::MainWindow> makeWindow(bool with3dView = false) {
  application();
  gui::MainWindow::Options options;
  options.with3dView = with3dView;
  options.quietErrors = true;
  auto window = std::make_unique<gui::MainWindow>(options);
  window->resize(1400, 900);
  window->show();
  return window;
}

inline Scenario defaultScenario(double duration) {
  Scenario s;
  s.simulation.duration = duration;
  return s;
}

inline QByteArray readAll(const QString& path) {
  QFile file(path);
  return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
}

/// Every QObject alive while the census exists, through Qt's object hooks (qtHookData, the interface GammaRay uses;
/// its header qhooks_p.h is private, so the layout is declared here and checked against the hook data's version).
/// Objects made before the census are not in it. count<QChart>() is then the number of live charts, whether a
/// widget still shows them or not (a chart released by QChartView::setChart belongs to nobody).
class QObjectCensus {
 public:
  QObjectCensus();
  ~QObjectCensus();
  bool valid() const { return valid_; }
  template <class T>
  int count() const {
    const std::lock_guard lock(mutex());
    int n = 0;
    for (QObject* object : live())
      if (qobject_cast<T*>(object)) ++n;
    return n;
  }

 private:
  static std::unordered_set<QObject*>& live() {
    static std::unordered_set<QObject*> objects;
    return objects;
  }
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static void added(QObject* object) {
    const std::lock_guard lock(mutex());
    live().insert(object);
  }
  static void removed(QObject* object) {
    const std::lock_guard lock(mutex());
    live().erase(object);
  }
  bool valid_ = false;
};

}  // namespace armlab::test

// Qt's hook table (qtcore/kernel/qhooks_p.h, hook data version 3 in Qt 6): [0] version, [1] size, [2] QT_VERSION,
// [3] AddQObject, [4] RemoveQObject callbacks, called from QObject's constructor and destructor.
extern quintptr Q_CORE_EXPORT qtHookData[];

inline armlab::test::QObjectCensus::QObjectCensus() {
  constexpr int kVersion = 0, kSize = 1, kQtVersion = 2, kAddQObject = 3, kRemoveQObject = 4;
  valid_ = qtHookData[kVersion] >= 1 && qtHookData[kSize] > kRemoveQObject && qtHookData[kQtVersion] == QT_VERSION &&
           qtHookData[kAddQObject] == 0 && qtHookData[kRemoveQObject] == 0;
  if (!valid_) return;
  live().clear();
  qtHookData[kAddQObject] = reinterpret_cast<quintptr>(&QObjectCensus::added);
  qtHookData[kRemoveQObject] = reinterpret_cast<quintptr>(&QObjectCensus::removed);
}

inline armlab::test::QObjectCensus::~QObjectCensus() {
  if (!valid_) return;
  qtHookData[3] = 0;
  qtHookData[4] = 0;
  const std::lock_guard lock(mutex());
  live().clear();
}
