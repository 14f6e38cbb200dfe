// The arm scene rendered off-screen through OSMesa (issue 3, item 6): the end effector is drawn where forward
// kinematics puts it, and the ghost of the desired pose differs from the arm when the tracking error is large.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "armlab/scenes/arm_scene.hpp"
#include "armlab/scenes/headless_renderer.hpp"

using namespace armlab::scenes;

namespace {

constexpr int kWidth = 480;
constexpr int kHeight = 360;
const std::vector<double> kLengths{7.75 / 8.75, 3.0 * 9.98 / (2.0 * 8.75)};

// Hue tests that survive the diffuse shading: the end effector's green/red ratio is 0.09, the joints' 0.58.
bool isEndEffectorRed(const std::uint8_t* p) { return p[0] > 100 && p[1] < 0.3 * p[0] && p[2] < 0.3 * p[0]; }
bool isJointOrange(const std::uint8_t* p) {
  return p[0] > 140 && p[1] > 0.4 * p[0] && p[1] < 0.85 * p[0] && p[2] < 0.4 * p[0];
}
bool isGhostGreen(const std::uint8_t* p) { return p[1] > p[0] + 30 && p[1] > p[2] + 30; }

struct Blob {
  int count = 0;
  double x = 0, y = 0;
};

// The floor grid and the world axes (red x) lie at z = −1.05·reach; blobs are searched above them.
int floorRow(const osg::Matrixd& view, const osg::Matrixd& projection);

template <class Predicate>
Blob findBlob(const RgbaImage& image, Predicate predicate, int x0 = 0, int y0 = 0, int x1 = kWidth, int y1 = kHeight) {
  Blob blob;
  for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x)
      if (predicate(image.at(x, y))) {
        ++blob.count;
        blob.x += x;
        blob.y += y;
      }
  if (blob.count) {
    blob.x /= blob.count;
    blob.y /= blob.count;
  }
  return blob;
}

// Closed-form FK of the planar arm, independent of chain_pose.cpp: thesis (x, y) → scene (x, z).
osg::Vec3d forwardKinematics(double q1, double q2) {
  return {kLengths[0] * std::cos(q1) + kLengths[1] * std::cos(q1 + q2), 0.0,
          kLengths[0] * std::sin(q1) + kLengths[1] * std::sin(q1 + q2)};
}

// World point → pixel (x right, y down) through the same view and projection the renderer uses.
osg::Vec2d toPixel(const osg::Vec3d& p, const osg::Matrixd& view, const osg::Matrixd& projection) {
  const osg::Vec3d ndc = p * view * projection;  // OSG row-vector convention, with the perspective divide
  return {(ndc.x() + 1.0) * 0.5 * kWidth, (1.0 - (ndc.y() + 1.0) * 0.5) * kHeight};
}

int floorRow(const osg::Matrixd& view, const osg::Matrixd& projection) {
  return static_cast<int>(toPixel(osg::Vec3d(0, 0, -1.05 * (kLengths[0] + kLengths[1])), view, projection).y()) - 4;
}

class SceneRender : public ::testing::Test {
 protected:
  SceneRender() : renderer(kWidth, kHeight) {
    scene.setReach(kLengths[0] + kLengths[1]);
    scene.frontView(kWidth, kHeight, view, projection);
  }
  RgbaImage draw(double q1, double q2, double qd1, double qd2) {
    scene.setPose(planarChainPose(kLengths, Eigen::Vector2d(q1, q2)),
                  planarChainPose(kLengths, Eigen::Vector2d(qd1, qd2)));
    return drawScene();
  }
  RgbaImage drawScene() {
    RgbaImage image = renderer.render(scene.root(), view, projection, ScenePalette::background);
    // For a person looking into a failure: ARMLAB_SCENE_DUMP=folder keeps every rendered frame.
    if (const char* folder = std::getenv("ARMLAB_SCENE_DUMP"))
      writePng(image, std::string(folder) + "/scene-" + std::to_string(frames++) + ".png");
    return image;
  }
  static inline int frames = 0;
  ArmScene scene;
  HeadlessRenderer renderer;
  osg::Matrixd view, projection;
};

}  // namespace

TEST_F(SceneRender, EndEffectorIsDrawnWhereForwardKinematicsPutsIt) {
  for (const auto& [q1, q2] : std::vector<std::pair<double, double>>{{0.3, 0.5}, {-0.8, 1.2}, {2.0, -0.6}}) {
    const RgbaImage image = draw(q1, q2, q1, q2);
    const Blob red = findBlob(image, isEndEffectorRed, 0, 0, kWidth, floorRow(view, projection));
    const osg::Vec2d expected = toPixel(forwardKinematics(q1, q2), view, projection);
    ASSERT_GT(red.count, 20) << "no end effector drawn at q = (" << q1 << ", " << q2 << ")";
    EXPECT_NEAR(red.x, expected.x(), 2.5) << "q = (" << q1 << ", " << q2 << ")";
    EXPECT_NEAR(red.y, expected.y(), 2.5) << "q = (" << q1 << ", " << q2 << ")";
  }
}

TEST_F(SceneRender, GhostDiffersFromTheArmWhenTheErrorIsLarge) {
  const double q1 = 0.3, q2 = 0.5;
  const double qd1 = q1 + 1.2, qd2 = q2 - 0.9;  // a large tracking error
  const osg::Vec2d ghostTip = toPixel(forwardKinematics(qd1, qd2), view, projection);
  const int box = 10;
  const auto nearGhostTip = [&](const RgbaImage& image) {
    return findBlob(image, isGhostGreen, static_cast<int>(ghostTip.x()) - box, static_cast<int>(ghostTip.y()) - box,
                    static_cast<int>(ghostTip.x()) + box, static_cast<int>(ghostTip.y()) + box);
  };
  const RgbaImage tracking = draw(q1, q2, q1, q2);
  const RgbaImage lagging = draw(q1, q2, qd1, qd2);
  EXPECT_EQ(nearGhostTip(tracking).count, 0) << "ghost drawn away from the arm although the error is zero";
  const Blob ghost = nearGhostTip(lagging);
  EXPECT_GT(ghost.count, 30);
  EXPECT_NEAR(ghost.x, ghostTip.x(), 4.0);
  EXPECT_NEAR(ghost.y, ghostTip.y(), 4.0);
  // The arm's own end effector has not moved with the ghost.
  const Blob red = findBlob(lagging, isEndEffectorRed, 0, 0, kWidth, floorRow(view, projection));
  const osg::Vec2d armTip = toPixel(forwardKinematics(q1, q2), view, projection);
  EXPECT_NEAR(red.x, armTip.x(), 2.5);
  EXPECT_NEAR(red.y, armTip.y(), 2.5);

  scene.setGhostVisible(false);
  EXPECT_EQ(nearGhostTip(draw(q1, q2, qd1, qd2)).count, 0) << "hidden ghost still drawn";
}

TEST_F(SceneRender, PrismaticJointIsDrawnAsASleeve) {
  // A SCARA-like chain: two revolute joints about the vertical, then a prismatic joint along −z.
  ChainPose pose;
  for (int i = 0; i < 3; ++i) pose.joints.push_back({});
  pose.joints[1].pose.translation() = Eigen::Vector3d(1.0, 0, 0);
  pose.joints[2].pose.translation() = Eigen::Vector3d(2.0, 0, 0);
  pose.joints[2].pose.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  pose.joints[2].type = JointType::Prismatic;
  pose.endEffector.translation() = Eigen::Vector3d(2.0, 0, -0.8);
  scene.setPose(pose, pose);
  const RgbaImage image = drawScene();
  const Blob red = findBlob(image, isEndEffectorRed, 0, 0, kWidth, floorRow(view, projection));
  const osg::Vec2d expected = toPixel(osg::Vec3d(2.0, 0, -0.8), view, projection);
  ASSERT_GT(red.count, 20);
  EXPECT_NEAR(red.x, expected.x(), 2.5);
  EXPECT_NEAR(red.y, expected.y(), 2.5);
  // The sleeve is wider than the revolute joints' links: orange (joint colour) pixels span its square section.
  const osg::Vec2d sleeve = toPixel(osg::Vec3d(2.0, 0, 0), view, projection);
  const Blob orange = findBlob(image, isJointOrange, static_cast<int>(sleeve.x()) - 20, static_cast<int>(sleeve.y()) - 30,
                               static_cast<int>(sleeve.x()) + 20, static_cast<int>(sleeve.y()) + 30);
  EXPECT_GT(orange.count, 40);
}
