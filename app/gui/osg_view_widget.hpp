#pragma once
// The OpenSceneGraph view embedded in the window. The scene is rendered on a thread of its own, into a framebuffer
// object of an off-screen QOpenGLContext; the frame is read back and the GUI thread paints only the last finished
// image. (A QOpenGLWidget would be the usual choice, but it switches the whole top-level window to OpenGL
// composition: under Xvfb with llvmpipe every chart repaint then cost ~200 ms instead of ~6 ms, docs/gui-engineering.md. And with
// the OSG frame on the GUI thread it was 51–59 % of a frame's paint time, its p99 6–7 ms: frames over 16 ms.)
//
// Who touches what: the scene graph (the ArmScene) belongs to the render thread once it runs; the GUI thread
// changes it only through changeScene(), whose changes the render thread applies, in order, before its next
// frame. The camera belongs to the GUI thread: mouse events go to a TrackballManipulator here and each frame takes
// a copy of its view and projection, so picking (pointOnPlane) is exact and never waits for a frame.
// Orbit (left), pan (middle or shift+left), zoom (wheel or right); double-click returns to the home view.
// In target-drag mode (the IK tab's "drag target") a plain left drag does not orbit: it moves the target on the
// horizontal plane through it (where the mouse ray meets that plane); with Ctrl held it moves the target up and
// down the vertical line through it (where the ray meets the vertical plane through the target that faces it).
#include <QImage>
#include <QWidget>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <osg/Matrixd>
#include <osg/ref_ptr>
#include <osgGA/EventQueue>
#include <osgGA/TrackballManipulator>

namespace armlab::scenes {
class ArmScene;
}

namespace armlab::gui {

class OsgViewWidget : public QWidget {
  Q_OBJECT
 public:
  explicit OsgViewWidget(QWidget* parent = nullptr);
  ~OsgViewWidget() override;
  /// False if no OpenGL context could be created (the widget then shows a note instead of the scene; scene changes
  /// still apply, on the GUI thread).
  bool valid() const;

  using SceneChange = std::function<void(scenes::ArmScene&)>;
  /// Queues a change of the scene for the render thread's next frame and asks for that frame. Changes apply in the
  /// order given; a frame that starts late takes all of them at once.
  void changeScene(SceneChange change);

  /// Puts the camera at `eye` looking at `center` (the manipulator's home as well).
  void setHome(const osg::Vec3d& eye, const osg::Vec3d& center, const osg::Vec3d& up);
  void goHome();

  /// Duration of the render thread's last frame (scene changes, OSG frame, read-back), ms.
  double lastFrameMilliseconds() const { return lastFrameMs_.load(std::memory_order_relaxed); }
  /// Frames the render thread has finished so far.
  std::uint64_t renderedFrames() const { return renderedFrames_.load(std::memory_order_acquire); }
  /// Trail points in the scene as of the last finished frame.
  int trailSize() const { return trailSize_.load(std::memory_order_relaxed); }
  /// The last finished frame (a shared copy).
  QImage frame() const;
  /// Waits (processing events) until a frame that includes every change and camera move made so far has been
  /// finished and painted, or `timeoutMs` passed; false on timeout or without a context. For tests and exports.
  bool waitForFrame(int timeoutMs = 5000);

  /// Target-drag mode on or off, with the target's position (scene coordinates, m).
  void setPlaneDrag(bool on, const osg::Vec3d& target);
  bool planeDrag() const { return planeDrag_; }
  /// The target moved (by a drag or otherwise): the next drag starts from here.
  void setDragTarget(const osg::Vec3d& target) { dragTarget_ = target; }
  /// Where the ray through widget position `position` (logical pixels) meets z = height; false if it is parallel
  /// to the plane or meets it behind the eye. Uses the current camera, rendered or not.
  bool pointOnPlane(const QPointF& position, double height, osg::Vec3d& p_W) const;
  /// The point of the vertical line through `through` nearest the ray through widget position `position`, taken
  /// where the ray meets the vertical plane through `through` that faces it; false if the ray is vertical.
  bool pointOnVerticalLine(const QPointF& position, const osg::Vec3d& through, osg::Vec3d& p_W) const;
  /// The widget position (logical pixels) where scene point p_W appears with the current camera.
  QPointF widgetPosition(const osg::Vec3d& p_W) const;

 signals:
  /// Target-drag mode: the left button pressed or dragged the target to this point (scene coordinates, m).
  void planeDragged(const osg::Vec3d& p_W);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  class Renderer;
  /// The widget's size in device pixels (at least 1×1).
  QSize devicePixels() const;
  void updateProjection(const QSize& pixels);
  /// Hands the events queued in events_ to the manipulator, then (if it handled one) the camera to the render thread.
  void handleEvents();
  /// The current camera to the render thread (with a frame request).
  void publishCamera();
  /// Sends `change` (may be empty) with the current camera to the render thread, numbered as the next request.
  void requestFrame(SceneChange change);
  /// view · projection · window of the current camera (OSG row-vector convention), in device pixels.
  osg::Matrixd viewProjectionWindow() const;
  int osgButton(const QMouseEvent* event) const;
  /// The mouse ray through widget position `position` (logical pixels): a point on it and its direction.
  void mouseRay(const QPointF& position, osg::Vec3d& near, osg::Vec3d& direction) const;
  /// Where a target drag in progress puts the target for the mouse at `position`; false if nowhere.
  bool dragPoint(const QPointF& position, osg::Vec3d& p_W) const;
  /// Called (queued) from the render thread when it finished a frame.
  void frameFinished();

  std::unique_ptr<scenes::ArmScene> scene_;
  osg::ref_ptr<osgGA::TrackballManipulator> manipulator_;
  osg::ref_ptr<osgGA::EventQueue> events_;
  osg::Matrixd projection_;
  QSize pixels_{1, 1};
  std::unique_ptr<Renderer> renderer_;  // null without an OpenGL context
  std::atomic<double> lastFrameMs_{0};
  std::atomic<std::uint64_t> renderedFrames_{0};
  std::atomic<int> trailSize_{0};
  std::atomic<bool> finishPosted_{false};
  std::uint64_t requestedFrames_ = 0;  // frame requests made so far (GUI thread)
  std::uint64_t paintedRequest_ = 0;   // the newest request included in a painted image (GUI thread)
  enum class TargetDrag { None, Horizontal, Vertical };
  bool planeDrag_ = false;
  TargetDrag targetDrag_ = TargetDrag::None;
  osg::Vec3d dragTarget_;
  double verticalGrabOffset_ = 0;  ///< a vertical drag: the grabbed point's height above the target's
};

}  // namespace armlab::gui
