// The embedded 3D view with its render thread (issue 3, item 3), under Xvfb with the xcb platform (the offscreen
// platform has no OpenGL): what the render thread draws agrees with the GUI thread's camera (the end effector is
// where picking puts it, before and after a camera move), scene changes apply in the order given, and a burst of
// changes is drawn as few frames showing the last one.
#include <gtest/gtest.h>

#include <QApplication>
#include <QImage>
#include <QTest>
#include <QWheelEvent>
#include <cmath>
#include <vector>

#include "armlab/scenes/arm_scene.hpp"
#include "armlab/scenes/chain_pose.hpp"
#include "osg_view_widget.hpp"

using armlab::gui::OsgViewWidget;
using armlab::scenes::ArmScene;

namespace {

QApplication& application() {
  static int argc = 1;
  static char name[] = "armlab_view_tests";
  static char* argv[] = {name, nullptr};
  static QApplication* app = new QApplication(argc, argv);  // never destroyed (Qt's statics go first)
  return *app;
}

const std::vector<double> kLengths{1.0, 0.8};

// The end effector's red survives the shading with green and blue under 0.3 of red (scene_render_test); the
// world x axis is red too, but it lies on the floor, far below the searched window.
bool isEndEffectorRed(QRgb p) { return qRed(p) > 100 && qGreen(p) < 0.3 * qRed(p) && qBlue(p) < 0.3 * qRed(p); }

struct Blob {
  int count = 0;
  double x = 0, y = 0;
};

// Red pixels within `radius` device pixels of `around`.
Blob redBlob(const QImage& image, QPointF around, int radius) {
  Blob blob;
  for (int y = std::max(0, static_cast<int>(around.y()) - radius); y < std::min(image.height(), static_cast<int>(around.y()) + radius); ++y)
    for (int x = std::max(0, static_cast<int>(around.x()) - radius); x < std::min(image.width(), static_cast<int>(around.x()) + radius); ++x)
      if (isEndEffectorRed(image.pixel(x, y))) {
        ++blob.count;
        blob.x += x;
        blob.y += y;
      }
  if (blob.count) blob.x /= blob.count, blob.y /= blob.count;
  return blob;
}

class ThreadedView : public ::testing::Test {
 protected:
  void SetUp() override {
    application();
    view = std::make_unique<OsgViewWidget>();
    view->resize(480, 360);
    view->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(view.get()));
    ASSERT_TRUE(view->valid()) << "no OpenGL context (is this running under Xvfb with QT_QPA_PLATFORM=xcb?)";
    const double reach = kLengths[0] + kLengths[1];
    view->changeScene([reach](ArmScene& scene) {
      scene.setReach(reach);
      scene.setGhostVisible(false);
      scene.setTrailVisible(false);
    });
    osg::Vec3d eye, center, up;
    ArmScene::homeViewForReach(reach, eye, center, up);
    view->setHome(eye, center, up);
  }
  // Poses the arm at q and returns where the GUI thread's camera puts its end effector, in device pixels.
  QPointF pose(double q1, double q2) {
    const armlab::scenes::ChainPose chain = armlab::scenes::planarChainPose(kLengths, Eigen::Vector2d(q1, q2));
    view->changeScene([chain](ArmScene& scene) { scene.setPose(chain, chain); });
    const Eigen::Vector3d p = chain.endEffector.translation();
    return view->widgetPosition(osg::Vec3d(p.x(), p.y(), p.z())) * view->devicePixelRatioF();
  }
  std::unique_ptr<OsgViewWidget> view;
};

}  // namespace

TEST_F(ThreadedView, DrawsTheEndEffectorWhereTheGuiCameraPutsIt) {
  const QPointF expected = pose(0.7, -1.1);
  ASSERT_TRUE(view->waitForFrame());
  const QImage image = view->frame();
  ASSERT_EQ(image.size(), view->size() * view->devicePixelRatioF());
  const Blob blob = redBlob(image, expected, 40);
  ASSERT_GT(blob.count, 20) << "no end effector near (" << expected.x() << ", " << expected.y() << ")";
  EXPECT_NEAR(blob.x, expected.x(), 3.0);
  EXPECT_NEAR(blob.y, expected.y(), 3.0);

  // Another pose: drawn at its new place, and gone from the old one.
  const QPointF moved = pose(1.6, 0.4);
  ASSERT_GT(std::hypot(moved.x() - expected.x(), moved.y() - expected.y()), 60.0) << "poses too close to tell apart";
  ASSERT_TRUE(view->waitForFrame());
  const QImage after = view->frame();
  const Blob there = redBlob(after, moved, 40);
  ASSERT_GT(there.count, 20);
  EXPECT_NEAR(there.x, moved.x(), 3.0);
  EXPECT_NEAR(there.y, moved.y(), 3.0);
  EXPECT_LT(redBlob(after, expected, 10).count, 5) << "the old pose is still drawn";
}

TEST_F(ThreadedView, FollowsACameraMoveMadeOnTheGuiThread) {
  const QPointF before = pose(0.4, 0.9);
  ASSERT_TRUE(view->waitForFrame());
  // Zoom in with the wheel: the manipulator (GUI thread) moves the camera, the render thread draws with it.
  const QPointF centre(view->width() / 2.0, view->height() / 2.0);
  for (int i = 0; i < 3; ++i) {
    QWheelEvent wheel(centre, view->mapToGlobal(centre), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                      Qt::NoScrollPhase, false);
    QCoreApplication::sendEvent(view.get(), &wheel);
  }
  const Eigen::Vector3d p = armlab::scenes::planarChainPose(kLengths, Eigen::Vector2d(0.4, 0.9)).endEffector.translation();
  const QPointF after = view->widgetPosition(osg::Vec3d(p.x(), p.y(), p.z())) * view->devicePixelRatioF();
  ASSERT_GT(std::hypot(after.x() - before.x(), after.y() - before.y()), 10.0) << "the wheel did not move the camera";
  ASSERT_TRUE(view->waitForFrame());
  const Blob blob = redBlob(view->frame(), after, 50);
  ASSERT_GT(blob.count, 20);
  EXPECT_NEAR(blob.x, after.x(), 3.0);
  EXPECT_NEAR(blob.y, after.y(), 3.0);
}

TEST_F(ThreadedView, AppliesChangesInOrderAndDrawsABurstAsFewFrames) {
  ASSERT_TRUE(view->waitForFrame());
  const std::uint64_t framesBefore = view->renderedFrames();
  view->changeScene([](ArmScene& scene) { scene.clearTrail(); });
  constexpr int kPoses = 400;
  for (int i = 0; i < kPoses; ++i) {
    const double q1 = 0.002 * i;
    const armlab::scenes::ChainPose chain = armlab::scenes::planarChainPose(kLengths, Eigen::Vector2d(q1, 0.5));
    view->changeScene([chain](ArmScene& scene) {
      scene.setPose(chain, chain);
      scene.appendTrailPoint(chain.endEffector.translation());
    });
  }
  ASSERT_TRUE(view->waitForFrame());
  EXPECT_EQ(view->trailSize(), kPoses) << "changes lost or applied out of order";
  const std::uint64_t frames = view->renderedFrames() - framesBefore;
  EXPECT_GE(frames, 1u);
  EXPECT_LT(frames, 100u) << "each change was drawn as a frame of its own";
  // The frame shows the last pose.
  const Eigen::Vector3d last = armlab::scenes::planarChainPose(kLengths, Eigen::Vector2d(0.002 * (kPoses - 1), 0.5)).endEffector.translation();
  const QPointF expected = view->widgetPosition(osg::Vec3d(last.x(), last.y(), last.z())) * view->devicePixelRatioF();
  const Blob blob = redBlob(view->frame(), expected, 40);
  ASSERT_GT(blob.count, 20);
  EXPECT_NEAR(blob.x, expected.x(), 3.0);
  EXPECT_NEAR(blob.y, expected.y(), 3.0);
  view->changeScene([](ArmScene& scene) { scene.clearTrail(); });
  ASSERT_TRUE(view->waitForFrame());
  EXPECT_EQ(view->trailSize(), 0);
}
