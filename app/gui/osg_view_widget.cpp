#include "osg_view_widget.hpp"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions>
#include <QPainter>
#include <QThread>
#include <QWheelEvent>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <osgViewer/Viewer>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>
#include <vector>

#include "armlab/scenes/arm_scene.hpp"

namespace armlab::gui {

namespace {

/// What a frame is drawn with: the GUI thread's camera at the time of the request.
struct Camera {
  osg::Matrixd view;
  osg::Matrixd projection;
  QSize pixels{1, 1};
  double ratio = 1;
};

/// The manipulator's side of osgViewer's action adapter, for handling events outside a viewer: every camera move
/// is published by the caller after handling, so there is nothing to request.
class CameraOnlyActions : public osgGA::GUIActionAdapter {
 public:
  void requestRedraw() override {}
  void requestContinuousUpdate(bool) override {}
  void requestWarpPointer(float, float) override {}
};

}  // namespace

/// The render thread: owns the GL context, the framebuffer, the OSG viewer and, while it runs, the scene graph.
/// Everything it shares with the GUI thread is below `mutex`; the GUI thread holds it only to queue a request and
/// to draw the last image (no GL work, no scene traversal under it).
class OsgViewWidget::Renderer {
 public:
  Renderer(OsgViewWidget* widget, scenes::ArmScene* scene, std::unique_ptr<QOpenGLContext> context,
           std::unique_ptr<QOffscreenSurface> surface)
      : widget_(widget), scene_(scene), context_(std::move(context)), surface_(std::move(surface)),
        viewer_(new osgViewer::Viewer) {
    viewer_->setThreadingModel(osgViewer::Viewer::SingleThreaded);
    viewer_->setUpViewerAsEmbeddedInWindow(0, 0, 1, 1);
    osg::Camera* camera = viewer_->getCamera();
    const float* bg = scenes::ScenePalette::background;
    camera->setClearColor(osg::Vec4(bg[0], bg[1], bg[2], bg[3]));
    // The projection is the GUI thread's. OSG still fits near and far to the scene at each cull (depth precision);
    // that leaves every pixel's ray, which is all picking uses, unchanged.
    viewer_->setSceneData(scene_->root());
    thread_.reset(QThread::create([this] { run(); }));
    thread_->setObjectName("armlab-osg-render");
    context_->moveToThread(thread_.get());
    thread_->start();
  }

  ~Renderer() {
    {
      std::lock_guard lock(mutex);
      stop_ = true;
    }
    wake_.notify_one();
    thread_->wait();
  }

  /// Queues `change` (may be empty) and the camera for the next frame; `request` numbers this request.
  void request(SceneChange change, const Camera& camera, std::uint64_t request) {
    {
      std::lock_guard lock(mutex);
      if (change) pending_.push_back(std::move(change));
      camera_ = camera;
      latestRequest_ = request;
      dirty_ = true;
    }
    wake_.notify_one();
  }

  // Shared with the GUI thread, under `mutex`.
  mutable std::mutex mutex;
  QImage front;                    ///< the last finished frame
  std::uint64_t frontRequest = 0;  ///< the newest request it includes

 private:
  void run() {
    // The GUI thread goes first when both want a core: its frames are what the user sees late, while a scene frame
    // that starts a few ms later is shown in the next GUI frame either way. SCHED_BATCH (no wake-up preemption of
    // the GUI thread, as the simulation thread) and nice 10 (a tenth of the GUI thread's share when both run; a
    // scene frame needs about a sixth of one core at 60 fps, so it still gets its frames on an idle second core).
    sched_param none{};
    sched_setscheduler(0, SCHED_BATCH, &none);
    setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);
    for (;;) {
      std::vector<SceneChange> changes;
      Camera camera;
      std::uint64_t request = 0;
      {
        std::unique_lock lock(mutex);
        wake_.wait(lock, [this] { return stop_ || dirty_; });
        if (stop_) break;
        changes.swap(pending_);
        camera = camera_;
        request = latestRequest_;
        dirty_ = false;
      }
      const auto start = std::chrono::steady_clock::now();
      for (SceneChange& change : changes) change(*scene_);
      widget_->trailSize_.store(scene_->trailSize(), std::memory_order_relaxed);
      if (!render(camera)) continue;
      {
        std::lock_guard lock(mutex);
        std::swap(front, back_);
        frontRequest = request;
      }
      widget_->lastFrameMs_.store(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count(),
                                  std::memory_order_relaxed);
      widget_->renderedFrames_.fetch_add(1, std::memory_order_release);
      // One queued notice at a time: the GUI thread paints the newest image whenever it gets to it.
      if (!widget_->finishPosted_.exchange(true))
        QMetaObject::invokeMethod(widget_, [widget = widget_] { widget->frameFinished(); }, Qt::QueuedConnection);
    }
    // OSG releases its GL objects with the context current, in the thread that owns it.
    if (context_->makeCurrent(surface_.get())) {
      viewer_ = nullptr;
      framebuffer_.reset();
      context_->doneCurrent();
    }
    viewer_ = nullptr;
    context_.reset();
  }

  /// One frame into back_; false if the context could not be made current.
  bool render(const Camera& camera) {
    if (!context_->makeCurrent(surface_.get())) return false;
    if (!framebuffer_ || framebuffer_->size() != camera.pixels) {
      framebuffer_ = std::make_unique<QOpenGLFramebufferObject>(camera.pixels, QOpenGLFramebufferObject::CombinedDepthStencil);
      auto* window = static_cast<osgViewer::GraphicsWindowEmbedded*>(viewer_->getCamera()->getGraphicsContext());
      window->resized(0, 0, camera.pixels.width(), camera.pixels.height());
      viewer_->getCamera()->setViewport(0, 0, camera.pixels.width(), camera.pixels.height());
    }
    framebuffer_->bind();
    static_cast<osgViewer::GraphicsWindowEmbedded*>(viewer_->getCamera()->getGraphicsContext())
        ->setDefaultFboId(framebuffer_->handle());
    viewer_->getCamera()->setViewMatrix(camera.view);
    viewer_->getCamera()->setProjectionMatrix(camera.projection);
    viewer_->frame();
    readBack(camera.pixels);
    back_.setDevicePixelRatio(camera.ratio);
    framebuffer_->release();
    context_->doneCurrent();
    return true;
  }

  /// The rendered framebuffer (bound, `size` device pixels) into back_, top row first.
  void readBack(const QSize& size) {
#if Q_BYTE_ORDER == Q_LITTLE_ENDIAN
    // Straight into the kept image: GL_BGRA bytes are QImage's RGB32 on a little-endian machine, so there is no
    // allocation and no format conversion per frame (toImage() allocated and converted every frame, spreading the
    // conversion over Qt's thread pool), and an opaque RGB32 image is painted by a plain copy. In the window back_
    // is not shared, so bits() does not detach; if a caller of frame() still holds the image that is now back_,
    // bits() copies it first and the caller keeps its frame.
    if (back_.size() != size || back_.format() != QImage::Format_RGB32) back_ = QImage(size, QImage::Format_RGB32);
    QOpenGLFunctions* gl = context_->functions();
    gl->glPixelStorei(GL_PACK_ALIGNMENT, 4);
    gl->glReadPixels(0, 0, size.width(), size.height(), GL_BGRA, GL_UNSIGNED_BYTE, back_.bits());
    // OpenGL's rows run bottom-up; and RGB32 wants an opaque alpha byte, which blended translucent parts (the
    // ghost) may have lowered in the framebuffer.
    const int width = size.width();
    for (int top = 0, bottom = size.height() - 1; top <= bottom; ++top, --bottom) {
      auto* a = reinterpret_cast<quint32*>(back_.scanLine(top));
      auto* b = reinterpret_cast<quint32*>(back_.scanLine(bottom));
      for (int x = 0; x < width; ++x) {
        const quint32 upper = a[x] | 0xff000000u;
        a[x] = b[x] | 0xff000000u;
        b[x] = upper;
      }
    }
#else
    back_ = framebuffer_->toImage();
#endif
  }

  OsgViewWidget* widget_;
  scenes::ArmScene* scene_;
  std::unique_ptr<QOpenGLContext> context_;
  std::unique_ptr<QOffscreenSurface> surface_;
  std::unique_ptr<QOpenGLFramebufferObject> framebuffer_;
  osg::ref_ptr<osgViewer::Viewer> viewer_;
  QImage back_;
  std::unique_ptr<QThread> thread_;
  // Under `mutex`:
  std::condition_variable wake_;
  std::vector<SceneChange> pending_;
  Camera camera_;
  std::uint64_t latestRequest_ = 0;
  bool dirty_ = false;
  bool stop_ = false;
};

OsgViewWidget::OsgViewWidget(QWidget* parent)
    : QWidget(parent), scene_(std::make_unique<scenes::ArmScene>()), manipulator_(new osgGA::TrackballManipulator),
      events_(new osgGA::EventQueue) {
  manipulator_->setAllowThrow(false);
  manipulator_->setNode(scene_->root());  // its zoom limits scale with the scene's size
  events_->getCurrentEventState()->setMouseYOrientation(osgGA::GUIEventAdapter::Y_INCREASING_DOWNWARDS);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(260, 220);
  setAttribute(Qt::WA_OpaquePaintEvent);
  updateProjection(devicePixels());
  osg::Vec3d eye, center, up;
  scene_->homeView(eye, center, up);
  manipulator_->setHomePosition(eye, center, up);
  manipulator_->home(0.0);

  QSurfaceFormat format;
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setProfile(QSurfaceFormat::CompatibilityProfile);
  auto context = std::make_unique<QOpenGLContext>();
  context->setFormat(format);
  // The surface is made on the GUI thread (Qt requires it) and used by the render thread.
  auto surface = std::make_unique<QOffscreenSurface>();
  surface->setFormat(format);
  surface->create();
  if (context->create() && surface->isValid() && context->makeCurrent(surface.get())) {
    context->doneCurrent();
    renderer_ = std::make_unique<Renderer>(this, scene_.get(), std::move(context), std::move(surface));
    publishCamera();
  }
}

OsgViewWidget::~OsgViewWidget() {
  renderer_.reset();  // joins the render thread, which releases its GL objects; the scene goes after it
}

bool OsgViewWidget::valid() const { return renderer_ != nullptr; }

void OsgViewWidget::changeScene(SceneChange change) {
  if (!change) return;
  if (!renderer_) {
    change(*scene_);  // no render thread: the scene is the GUI thread's
    trailSize_.store(scene_->trailSize(), std::memory_order_relaxed);
    return;
  }
  requestFrame(std::move(change));
}

void OsgViewWidget::publishCamera() {
  if (renderer_) requestFrame({});
}

void OsgViewWidget::requestFrame(SceneChange change) {
  Camera camera;
  camera.view = manipulator_->getInverseMatrix();
  camera.projection = projection_;
  camera.pixels = pixels_;
  camera.ratio = devicePixelRatioF();
  renderer_->request(std::move(change), camera, ++requestedFrames_);
}

QImage OsgViewWidget::frame() const {
  if (!renderer_) return {};
  std::lock_guard lock(renderer_->mutex);
  return renderer_->front;
}

bool OsgViewWidget::waitForFrame(int timeoutMs) {
  if (!renderer_) return false;
  const std::uint64_t wanted = requestedFrames_;
  QElapsedTimer clock;
  clock.start();
  while (paintedRequest_ < wanted) {
    if (clock.elapsed() > timeoutMs) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    {
      std::lock_guard lock(renderer_->mutex);
      if (renderer_->frontRequest < wanted) continue;
    }
    repaint();  // paints the finished image now, so paintedRequest_ follows
  }
  return true;
}

void OsgViewWidget::frameFinished() {
  finishPosted_.store(false);
  update();
}

void OsgViewWidget::setHome(const osg::Vec3d& eye, const osg::Vec3d& center, const osg::Vec3d& up) {
  manipulator_->setHomePosition(eye, center, up);
  goHome();
}

void OsgViewWidget::goHome() {
  manipulator_->home(0.0);
  publishCamera();
}

QSize OsgViewWidget::devicePixels() const {
  const double ratio = devicePixelRatioF();
  return {std::max(1, static_cast<int>(width() * ratio)), std::max(1, static_cast<int>(height() * ratio))};
}

void OsgViewWidget::updateProjection(const QSize& pixels) {
  pixels_ = pixels;
  events_->windowResize(0, 0, pixels.width(), pixels.height());
  projection_ = osg::Matrixd::perspective(35.0, static_cast<double>(pixels.width()) / pixels.height(), 0.05, 200.0);
}

osg::Matrixd OsgViewWidget::viewProjectionWindow() const {
  // The same matrices the next frame is drawn with (OSG's viewport window matrix for pixels_).
  const osg::Matrixd window = osg::Matrixd::translate(1.0, 1.0, 1.0) *
                              osg::Matrixd::scale(0.5 * pixels_.width(), 0.5 * pixels_.height(), 0.5);
  return manipulator_->getInverseMatrix() * projection_ * window;
}

void OsgViewWidget::mouseRay(const QPointF& position, osg::Vec3d& near, osg::Vec3d& direction) const {
  const double ratio = devicePixelRatioF();
  // OSG's window y grows upwards, Qt's downwards.
  const double x = position.x() * ratio, y = static_cast<double>(pixels_.height()) - position.y() * ratio;
  const osg::Matrixd inverse = osg::Matrixd::inverse(viewProjectionWindow());
  near = osg::Vec3d(x, y, 0.0) * inverse;
  direction = osg::Vec3d(x, y, 1.0) * inverse - near;
}

bool OsgViewWidget::pointOnPlane(const QPointF& position, double height, osg::Vec3d& p_W) const {
  osg::Vec3d near, direction;
  mouseRay(position, near, direction);
  if (std::abs(direction.z()) < 1e-12) return false;
  const double s = (height - near.z()) / direction.z();
  if (!(s > 0.0)) return false;
  p_W = near + direction * s;
  return true;
}

bool OsgViewWidget::pointOnVerticalLine(const QPointF& position, const osg::Vec3d& through, osg::Vec3d& p_W) const {
  osg::Vec3d near, direction;
  mouseRay(position, near, direction);
  // The plane's normal is the ray's horizontal direction, so the plane faces the viewer whatever the orbit.
  osg::Vec3d normal(direction.x(), direction.y(), 0.0);
  if (normal.length() < 1e-9 * direction.length()) return false;  // looking straight down: no height to read
  normal.normalize();
  const double s = (normal * (through - near)) / (normal * direction);
  if (!(s > 0.0)) return false;
  p_W = osg::Vec3d(through.x(), through.y(), (near + direction * s).z());
  return true;
}

bool OsgViewWidget::dragPoint(const QPointF& position, osg::Vec3d& p_W) const {
  if (targetDrag_ == TargetDrag::Vertical) {
    if (!pointOnVerticalLine(position, dragTarget_, p_W)) return false;
    p_W.z() -= verticalGrabOffset_;
    return true;
  }
  return targetDrag_ == TargetDrag::Horizontal && pointOnPlane(position, dragTarget_.z(), p_W);
}

QPointF OsgViewWidget::widgetPosition(const osg::Vec3d& p_W) const {
  const double ratio = devicePixelRatioF();
  const osg::Vec3d window = p_W * viewProjectionWindow();
  return {window.x() / ratio, (static_cast<double>(pixels_.height()) - window.y()) / ratio};
}

void OsgViewWidget::setPlaneDrag(bool on, const osg::Vec3d& target) {
  planeDrag_ = on;
  dragTarget_ = target;
  targetDrag_ = TargetDrag::None;
  setCursor(on ? Qt::CrossCursor : Qt::ArrowCursor);
}

void OsgViewWidget::paintEvent(QPaintEvent* event) {
  (void)event;
  QPainter painter(this);
  if (renderer_) {
    std::lock_guard lock(renderer_->mutex);  // the render thread waits for this copy only to swap its next image in
    if (!renderer_->front.isNull()) {
      painter.drawImage(QPoint(0, 0), renderer_->front);
      paintedRequest_ = renderer_->frontRequest;
      return;
    }
  }
  painter.fillRect(rect(), QColor(40, 43, 51));
  painter.setPen(Qt::white);
  painter.drawText(rect(), Qt::AlignCenter, renderer_ ? tr("3D view: rendering…") : tr("3D view unavailable: no OpenGL context"));
}

void OsgViewWidget::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  // The projection follows the size at once (not only at the next rendered frame), so picking works before it.
  updateProjection(devicePixels());
  publishCamera();
}

int OsgViewWidget::osgButton(const QMouseEvent* event) const {
  switch (event->button()) {
    case Qt::LeftButton: return (event->modifiers() & Qt::ShiftModifier) ? 2 : 1;
    case Qt::MiddleButton: return 2;
    case Qt::RightButton: return 3;
    default: return 0;
  }
}

void OsgViewWidget::handleEvents() {
  osgGA::EventQueue::Events queued;
  events_->takeEvents(queued);
  CameraOnlyActions actions;
  bool handled = false;
  for (const osg::ref_ptr<osgGA::Event>& event : queued)
    if (const osgGA::GUIEventAdapter* adapter = event->asGUIEventAdapter())
      handled = manipulator_->handle(*adapter, actions) || handled;
  if (handled) publishCamera();  // a frame only when the camera may have moved
}

void OsgViewWidget::mousePressEvent(QMouseEvent* event) {
  if (planeDrag_ && event->button() == Qt::LeftButton && !(event->modifiers() & Qt::ShiftModifier)) {
    targetDrag_ = (event->modifiers() & Qt::ControlModifier) ? TargetDrag::Vertical : TargetDrag::Horizontal;
    // A press moves the target under the mouse on the horizontal plane. A Ctrl press only grabs the height: the
    // drag then moves the target by as much as the mouse moves along the line, so it does not jump to the mouse.
    osg::Vec3d p_W;
    verticalGrabOffset_ = 0;
    if (targetDrag_ == TargetDrag::Vertical) {
      if (pointOnVerticalLine(event->position(), dragTarget_, p_W)) verticalGrabOffset_ = p_W.z() - dragTarget_.z();
    } else if (dragPoint(event->position(), p_W)) {
      emit planeDragged(p_W);
    }
    event->accept();
    return;
  }
  const QPointF p = event->position() * devicePixelRatioF();
  events_->mouseButtonPress(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<unsigned>(osgButton(event)));
  handleEvents();
}

void OsgViewWidget::mouseReleaseEvent(QMouseEvent* event) {
  if (targetDrag_ != TargetDrag::None && event->button() == Qt::LeftButton) {
    targetDrag_ = TargetDrag::None;
    event->accept();
    return;
  }
  const QPointF p = event->position() * devicePixelRatioF();
  events_->mouseButtonRelease(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<unsigned>(osgButton(event)));
  handleEvents();
}

void OsgViewWidget::mouseMoveEvent(QMouseEvent* event) {
  if (targetDrag_ != TargetDrag::None) {
    osg::Vec3d p_W;
    if (dragPoint(event->position(), p_W)) emit planeDragged(p_W);
    event->accept();
    return;
  }
  const QPointF p = event->position() * devicePixelRatioF();
  events_->mouseMotion(static_cast<float>(p.x()), static_cast<float>(p.y()));
  handleEvents();
}

void OsgViewWidget::mouseDoubleClickEvent(QMouseEvent* event) {
  (void)event;
  goHome();
}

void OsgViewWidget::wheelEvent(QWheelEvent* event) {
  events_->mouseScroll(event->angleDelta().y() > 0 ? osgGA::GUIEventAdapter::SCROLL_UP
                                                   : osgGA::GUIEventAdapter::SCROLL_DOWN);
  handleEvents();
}

}  // namespace armlab::gui
