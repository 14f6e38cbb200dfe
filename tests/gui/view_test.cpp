// The embedded 3D view with its render thread (issue 3, item 3), under Xvfb with the xcb platform (the offscreen
// platform has no OpenGL): what the render thread draws agrees with the GUI thread's camera (the end effector is
// where picking puts it, before and after a camera move), scene changes apply in the order given, and a burst of
// changes is drawn as few frames showing the last one.
#include <gtest/gtest.h>

#include <QApplication>
#include <QImage>
#include <QTest>
#include <QWheelEvent>
#include <chrono>
#include <cmath>
#include <vector>

#include "armlab/scenes/arm_scene.hpp"
#include "armlab/scenes/chain_pose.hpp"
#include "armlab/model/robot_library.hpp"
#include "armlab/scenario/robot_defaults.hpp"
#include "armlab/sim/simulator.hpp"
#include "armlab/scenes/urdf_visuals.hpp"
#include "main_window.hpp"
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

namespace {

// Pixels of the shipped UR5e's "joint" material (0.2, 0.5, 0.75) under the scene's lighting: blue ahead, green at
// about two thirds of it, little red. The world z axis (green under half of blue), the grey-blue links of the
// cylinders (red over two thirds of blue) and the floor do not pass.
bool isUr5eJointBlue(QRgb p) {
  const double r = qRed(p), g = qGreen(p), b = qBlue(p);
  return b > 60 && g > 0.55 * b && g < 0.85 * b && r < 0.4 * b;
}
// ArmScene's own joint colour (ScenePalette::joint, orange): red ahead, green at about half of it, little blue.
bool isSceneJointOrange(QRgb p) {
  const double r = qRed(p), g = qGreen(p), b = qBlue(p);
  return r > 80 && g > 0.35 * r && g < 0.8 * r && b < 0.3 * r;
}
int countPixels(const QImage& image, bool (*test)(QRgb)) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) n += test(image.pixel(x, y));
  return n;
}

}  // namespace

// Issue 13, item 6: in the workbench a URDF robot with visual elements is drawn from them, as `armlab-cli render`
// draws it, instead of its DH cylinders; a robot without visuals (the DH-coded PUMA) gets the cylinders back. The
// visuals follow the run: after it, their last frame is where forward kinematics puts the last recorded q.
TEST(WindowView, DrawsAUrdfRobotFromItsOwnVisuals) {
  application();
  armlab::gui::MainWindow::Options options;
  options.quietErrors = true;
  armlab::gui::MainWindow window(options);
  window.resize(1280, 720);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  auto* view = window.findChild<OsgViewWidget*>();
  ASSERT_NE(view, nullptr);
  ASSERT_TRUE(view->valid()) << "no OpenGL context (is this running under Xvfb with QT_QPA_PLATFORM=xcb?)";
  const auto frameAfter = [&](const armlab::Scenario& scenario) {
    EXPECT_TRUE(window.setScenario(scenario)) << window.lastError().toStdString();
    view->changeScene([](ArmScene&) {});
    EXPECT_TRUE(view->waitForFrame());
    return view->frame();
  };
  armlab::Scenario base;
  base.simulation.duration = 0.5;
  const QImage ur5e = frameAfter(armlab::scenarioForRobot(base, "ur5e"));
  ASSERT_NE(window.robotVisuals(), nullptr);
  EXPECT_GT(countPixels(ur5e, isUr5eJointBlue), 80) << "the UR5e's own joint housings are not drawn";
  EXPECT_LT(countPixels(ur5e, isSceneJointOrange), 20) << "the DH cylinders are drawn over the URDF visuals";

  // The visuals follow the run: at its end they show the last recorded q (near q_d(0.5): CTC on the exact model),
  // each body where forward kinematics puts it.
  const armlab::Scenario moving = window.scenario();
  window.play();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while ((window.latestTime() < 0.5 - 1e-9 || window.runner().playing()) && std::chrono::steady_clock::now() < deadline)
    QTest::qWait(20);
  ASSERT_GE(window.latestTime(), 0.5 - 1e-9);
  QTest::qWait(100);  // the last frame's scene change
  armlab::Vector shown;
  osg::Matrixd lastBody;
  const auto* visuals = window.robotVisuals();
  view->changeScene([&](ArmScene&) {  // read on the render thread, which owns the scene
    shown = visuals->pose();
    lastBody = visuals->frameMatrix(static_cast<int>(shown.size()));
  });
  ASSERT_TRUE(view->waitForFrame());
  const armlab::UrdfRobot robot = armlab::importShippedUrdfRobot("ur5e");
  const armlab::SimulationSetup setup = armlab::buildSimulation(moving);
  armlab::TrajectorySample end(robot.dynamics.dof());
  setup.trajectory->evaluate(0.5, end);
  ASSERT_EQ(shown.size(), end.position.size());
  EXPECT_LT((shown - end.position).cwiseAbs().maxCoeff(), 0.05) << "the visuals do not show the run's last pose";
  EXPECT_GT((shown - setup.initialPosition).cwiseAbs().maxCoeff(), 0.01) << "the visuals did not move with the run";
  const Eigen::Vector3d expected = (robot.base * armlab::forwardKinematics(robot.dynamics.chain(), shown)).translation();
  const osg::Vec3d drawn = lastBody.getTrans();
  EXPECT_NEAR(drawn.x(), expected.x(), 1e-9);
  EXPECT_NEAR(drawn.y(), expected.y(), 1e-9);
  EXPECT_NEAR(drawn.z(), expected.z(), 1e-9);

  const QImage puma = frameAfter(armlab::scenarioForRobot(base, "puma560"));
  EXPECT_EQ(window.robotVisuals(), nullptr);
  EXPECT_GT(countPixels(puma, isSceneJointOrange), 100) << "the DH-coded PUMA lost its cylinders";
  EXPECT_LT(countPixels(puma, isUr5eJointBlue), 20) << "the UR5e's visuals outlived its scenario";
}
