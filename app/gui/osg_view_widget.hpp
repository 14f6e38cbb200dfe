#pragma once
// The OpenSceneGraph view embedded in the window. OSG renders into a framebuffer object of an off-screen
// QOpenGLContext; the frame is read back and painted as an image by a plain QWidget. A QOpenGLWidget would be the
// usual choice, but it switches the whole top-level window to OpenGL composition: under Xvfb with llvmpipe every
// chart repaint then cost ~200 ms instead of ~6 ms (measured, docs/gui.md). Orbit (left), pan (middle or
// shift+left), zoom (wheel or right) with OSG's TrackballManipulator; double-click returns to the home view.
// In plane-drag mode (the IK tab's "drag target") a plain left drag does not orbit: it reports where the mouse ray
// meets the horizontal plane z = height (the plane of the target), in scene coordinates.
#include <QImage>
#include <QWidget>
#include <cstdint>
#include <memory>
#include <osg/ref_ptr>
#include <osgViewer/GraphicsWindow>
#include <osgViewer/Viewer>

class QOpenGLContext;
class QOffscreenSurface;
class QOpenGLFramebufferObject;

namespace armlab::gui {

class OsgViewWidget : public QWidget {
  Q_OBJECT
 public:
  explicit OsgViewWidget(QWidget* parent = nullptr);
  ~OsgViewWidget() override;
  /// False if no OpenGL context could be created (the widget then shows a note instead of the scene).
  bool valid() const { return context_ != nullptr; }
  void setScene(osg::Node* scene);
  /// Puts the camera at `eye` looking at `center` (the manipulator's home as well).
  void setHome(const osg::Vec3d& eye, const osg::Vec3d& center, const osg::Vec3d& up);
  void goHome();
  /// Duration of the last OSG frame with its read-back (ms), for the benchmark mode.
  double lastFrameMilliseconds() const { return lastFrameMs_; }
  /// Frames rendered so far (the benchmark counts only the frames in which the view rendered).
  std::uint64_t renderedFrames() const { return renderedFrames_; }
  /// The last rendered frame.
  const QImage& frame() const { return image_; }

  /// Plane-drag mode on or off, and the height of the horizontal plane z = height (m) that drags move on.
  void setPlaneDrag(bool on, double height);
  bool planeDrag() const { return planeDrag_; }
  void setPlaneHeight(double height) { planeHeight_ = height; }
  /// Where the ray through widget position `position` (logical pixels) meets z = height; false if it is parallel
  /// to the plane or meets it behind the eye. Uses the current camera, rendered or not.
  bool pointOnPlane(const QPointF& position, double height, osg::Vec3d& p_W) const;
  /// The widget position (logical pixels) where scene point p_W appears.
  QPointF widgetPosition(const osg::Vec3d& p_W) const;

 signals:
  /// Plane-drag mode: the left button pressed or dragged to this point of the plane (scene coordinates, m).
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
  void renderFrame();
  /// The rendered framebuffer (bound, `size` device pixels) into image_, top row first.
  void readBack(const QSize& size);
  void updateProjection(const QSize& pixels);
  /// view · projection · window of the current camera (OSG row-vector convention), in device pixels.
  osg::Matrixd viewProjectionWindow() const;
  osgGA::EventQueue* events() const { return window_->getEventQueue(); }
  int osgButton(const QMouseEvent* event) const;
  std::unique_ptr<QOpenGLContext> context_;
  std::unique_ptr<QOffscreenSurface> surface_;
  std::unique_ptr<QOpenGLFramebufferObject> framebuffer_;
  osg::ref_ptr<osgViewer::Viewer> viewer_;
  osg::ref_ptr<osgViewer::GraphicsWindowEmbedded> window_;
  QImage image_;
  double lastFrameMs_ = 0;
  std::uint64_t renderedFrames_ = 0;
  bool planeDrag_ = false;
  bool draggingOnPlane_ = false;
  double planeHeight_ = 0;
};

}  // namespace armlab::gui
