#include "osg_view_widget.hpp"

#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions>
#include <QPainter>
#include <QWheelEvent>
#include <chrono>
#include <cmath>
#include <osgGA/TrackballManipulator>

#include "armlab/scenes/arm_scene.hpp"

namespace armlab::gui {

OsgViewWidget::OsgViewWidget(QWidget* parent) : QWidget(parent), viewer_(new osgViewer::Viewer) {
  window_ = viewer_->setUpViewerAsEmbeddedInWindow(0, 0, std::max(1, width()), std::max(1, height()));
  viewer_->setThreadingModel(osgViewer::Viewer::SingleThreaded);
  const float* bg = scenes::ScenePalette::background;
  viewer_->getCamera()->setClearColor(osg::Vec4(bg[0], bg[1], bg[2], bg[3]));
  auto* manipulator = new osgGA::TrackballManipulator;
  manipulator->setAllowThrow(false);
  viewer_->setCameraManipulator(manipulator);
  events()->getCurrentEventState()->setMouseYOrientation(osgGA::GUIEventAdapter::Y_INCREASING_DOWNWARDS);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(260, 220);
  setAttribute(Qt::WA_OpaquePaintEvent);

  QSurfaceFormat format;
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setProfile(QSurfaceFormat::CompatibilityProfile);
  auto context = std::make_unique<QOpenGLContext>();
  context->setFormat(format);
  surface_ = std::make_unique<QOffscreenSurface>();
  surface_->setFormat(format);
  surface_->create();
  if (context->create() && surface_->isValid() && context->makeCurrent(surface_.get())) {
    context->doneCurrent();
    context_ = std::move(context);
  }
}

OsgViewWidget::~OsgViewWidget() {
  if (context_ && context_->makeCurrent(surface_.get())) {
    viewer_ = nullptr;  // OSG releases its GL objects with the context current
    framebuffer_.reset();
    context_->doneCurrent();
  }
}

void OsgViewWidget::setScene(osg::Node* scene) { viewer_->setSceneData(scene); }

void OsgViewWidget::setHome(const osg::Vec3d& eye, const osg::Vec3d& center, const osg::Vec3d& up) {
  viewer_->getCameraManipulator()->setHomePosition(eye, center, up);
  goHome();
}

void OsgViewWidget::goHome() {
  viewer_->home();
  update();
}

void OsgViewWidget::renderFrame() {
  const double ratio = devicePixelRatioF();
  const QSize size(std::max(1, static_cast<int>(width() * ratio)), std::max(1, static_cast<int>(height() * ratio)));
  if (!context_ || !context_->makeCurrent(surface_.get())) return;
  const auto start = std::chrono::steady_clock::now();
  if (!framebuffer_ || framebuffer_->size() != size) {
    framebuffer_ = std::make_unique<QOpenGLFramebufferObject>(size, QOpenGLFramebufferObject::CombinedDepthStencil);
    updateProjection(size);
  }
  framebuffer_->bind();
  window_->setDefaultFboId(framebuffer_->handle());
  viewer_->frame();
  readBack(size);
  image_.setDevicePixelRatio(ratio);
  framebuffer_->release();
  context_->doneCurrent();
  lastFrameMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ++renderedFrames_;
}

void OsgViewWidget::readBack(const QSize& size) {
#if Q_BYTE_ORDER == Q_LITTLE_ENDIAN
  // Straight into the kept image: GL_BGRA bytes are QImage's RGB32 on a little-endian machine, so there is no
  // allocation and no format conversion per frame (toImage() allocated and converted every frame, the conversion
  // spread over Qt's thread pool whose wake-ups preempted the GUI thread mid-frame), and an opaque RGB32 image is
  // painted by a plain copy.
  if (image_.size() != size || image_.format() != QImage::Format_RGB32) image_ = QImage(size, QImage::Format_RGB32);
  QOpenGLFunctions* gl = context_->functions();
  gl->glPixelStorei(GL_PACK_ALIGNMENT, 4);
  gl->glReadPixels(0, 0, size.width(), size.height(), GL_BGRA, GL_UNSIGNED_BYTE, image_.bits());
  // OpenGL's rows run bottom-up; and RGB32 wants an opaque alpha byte, which blended translucent parts (the ghost)
  // may have lowered in the framebuffer.
  const int width = size.width();
  for (int top = 0, bottom = size.height() - 1; top <= bottom; ++top, --bottom) {
    auto* a = reinterpret_cast<quint32*>(image_.scanLine(top));
    auto* b = reinterpret_cast<quint32*>(image_.scanLine(bottom));
    for (int x = 0; x < width; ++x) {
      const quint32 upper = a[x] | 0xff000000u;
      a[x] = b[x] | 0xff000000u;
      b[x] = upper;
    }
  }
#else
  image_ = framebuffer_->toImage();
#endif
}

void OsgViewWidget::updateProjection(const QSize& pixels) {
  window_->resized(0, 0, pixels.width(), pixels.height());
  events()->windowResize(0, 0, pixels.width(), pixels.height());
  viewer_->getCamera()->setViewport(0, 0, pixels.width(), pixels.height());
  viewer_->getCamera()->setProjectionMatrixAsPerspective(35.0, static_cast<double>(pixels.width()) / pixels.height(), 0.05, 200.0);
}

osg::Matrixd OsgViewWidget::viewProjectionWindow() const {
  const osg::Camera* camera = viewer_->getCamera();
  // The manipulator's matrix, not the camera's: the camera takes it only in the next frame().
  const osg::Matrixd view = viewer_->getCameraManipulator()->getInverseMatrix();
  return view * camera->getProjectionMatrix() * camera->getViewport()->computeWindowMatrix();
}

bool OsgViewWidget::pointOnPlane(const QPointF& position, double height, osg::Vec3d& p_W) const {
  const double ratio = devicePixelRatioF();
  // OSG's window y grows upwards, Qt's downwards.
  const double x = position.x() * ratio, y = static_cast<double>(viewer_->getCamera()->getViewport()->height()) - position.y() * ratio;
  const osg::Matrixd inverse = osg::Matrixd::inverse(viewProjectionWindow());
  const osg::Vec3d near = osg::Vec3d(x, y, 0.0) * inverse, far = osg::Vec3d(x, y, 1.0) * inverse;
  const osg::Vec3d direction = far - near;
  if (std::abs(direction.z()) < 1e-12) return false;
  const double s = (height - near.z()) / direction.z();
  if (!(s > 0.0)) return false;
  p_W = near + direction * s;
  return true;
}

QPointF OsgViewWidget::widgetPosition(const osg::Vec3d& p_W) const {
  const double ratio = devicePixelRatioF();
  const osg::Vec3d window = p_W * viewProjectionWindow();
  return {window.x() / ratio, (static_cast<double>(viewer_->getCamera()->getViewport()->height()) - window.y()) / ratio};
}

void OsgViewWidget::setPlaneDrag(bool on, double height) {
  planeDrag_ = on;
  planeHeight_ = height;
  draggingOnPlane_ = false;
  setCursor(on ? Qt::CrossCursor : Qt::ArrowCursor);
}

void OsgViewWidget::paintEvent(QPaintEvent* event) {
  (void)event;
  renderFrame();
  QPainter painter(this);
  if (image_.isNull()) {
    painter.fillRect(rect(), QColor(40, 43, 51));
    painter.setPen(Qt::white);
    painter.drawText(rect(), Qt::AlignCenter, tr("3D view unavailable: no OpenGL context"));
    return;
  }
  painter.drawImage(QPoint(0, 0), image_);
}

void OsgViewWidget::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  // The projection follows the size at once (not only at the next rendered frame), so picking works before it.
  const double ratio = devicePixelRatioF();
  updateProjection(QSize(std::max(1, static_cast<int>(width() * ratio)), std::max(1, static_cast<int>(height() * ratio))));
  update();
}

int OsgViewWidget::osgButton(const QMouseEvent* event) const {
  switch (event->button()) {
    case Qt::LeftButton: return (event->modifiers() & Qt::ShiftModifier) ? 2 : 1;
    case Qt::MiddleButton: return 2;
    case Qt::RightButton: return 3;
    default: return 0;
  }
}

void OsgViewWidget::mousePressEvent(QMouseEvent* event) {
  if (planeDrag_ && event->button() == Qt::LeftButton && !(event->modifiers() & Qt::ShiftModifier)) {
    draggingOnPlane_ = true;
    osg::Vec3d p_W;
    if (pointOnPlane(event->position(), planeHeight_, p_W)) emit planeDragged(p_W);
    event->accept();
    return;
  }
  events()->mouseButtonPress(static_cast<float>(event->position().x() * devicePixelRatioF()),
                             static_cast<float>(event->position().y() * devicePixelRatioF()),
                             static_cast<unsigned>(osgButton(event)));
  update();
}

void OsgViewWidget::mouseReleaseEvent(QMouseEvent* event) {
  if (draggingOnPlane_ && event->button() == Qt::LeftButton) {
    draggingOnPlane_ = false;
    event->accept();
    return;
  }
  events()->mouseButtonRelease(static_cast<float>(event->position().x() * devicePixelRatioF()),
                               static_cast<float>(event->position().y() * devicePixelRatioF()),
                               static_cast<unsigned>(osgButton(event)));
  update();
}

void OsgViewWidget::mouseMoveEvent(QMouseEvent* event) {
  if (draggingOnPlane_) {
    osg::Vec3d p_W;
    if (pointOnPlane(event->position(), planeHeight_, p_W)) emit planeDragged(p_W);
    event->accept();
    return;
  }
  events()->mouseMotion(static_cast<float>(event->position().x() * devicePixelRatioF()),
                        static_cast<float>(event->position().y() * devicePixelRatioF()));
  update();
}

void OsgViewWidget::mouseDoubleClickEvent(QMouseEvent* event) {
  (void)event;
  goHome();
}

void OsgViewWidget::wheelEvent(QWheelEvent* event) {
  events()->mouseScroll(event->angleDelta().y() > 0 ? osgGA::GUIEventAdapter::SCROLL_UP
                                                    : osgGA::GUIEventAdapter::SCROLL_DOWN);
  update();
}

}  // namespace armlab::gui
