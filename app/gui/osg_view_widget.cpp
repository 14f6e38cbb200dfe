#include "osg_view_widget.hpp"

#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QPainter>
#include <QWheelEvent>
#include <chrono>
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
    window_->resized(0, 0, size.width(), size.height());
    events()->windowResize(0, 0, size.width(), size.height());
    viewer_->getCamera()->setViewport(0, 0, size.width(), size.height());
    viewer_->getCamera()->setProjectionMatrixAsPerspective(35.0, static_cast<double>(size.width()) / size.height(), 0.05, 200.0);
  }
  framebuffer_->bind();
  window_->setDefaultFboId(framebuffer_->handle());
  viewer_->frame();
  image_ = framebuffer_->toImage();
  image_.setDevicePixelRatio(ratio);
  framebuffer_->release();
  context_->doneCurrent();
  lastFrameMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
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
  events()->mouseButtonPress(static_cast<float>(event->position().x() * devicePixelRatioF()),
                             static_cast<float>(event->position().y() * devicePixelRatioF()),
                             static_cast<unsigned>(osgButton(event)));
  update();
}

void OsgViewWidget::mouseReleaseEvent(QMouseEvent* event) {
  events()->mouseButtonRelease(static_cast<float>(event->position().x() * devicePixelRatioF()),
                               static_cast<float>(event->position().y() * devicePixelRatioF()),
                               static_cast<unsigned>(osgButton(event)));
  update();
}

void OsgViewWidget::mouseMoveEvent(QMouseEvent* event) {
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
