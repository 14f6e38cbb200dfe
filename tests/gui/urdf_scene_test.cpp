// A URDF robot's own visual elements rendered off-screen through OSMesa (issue 13, item 6): the UR5e-like arm of
// resources/robots/ with a red sphere added on its flange is drawn with the sphere where forward kinematics of the
// imported chain (base · T_0n(q) · tip offset) puts the flange, at several configurations; and a chain without
// visuals (the PUMA's DH model) is drawn from its DH frames.
#include <gtest/gtest.h>

#include <cstdlib>

#include "armlab/model/robot_library.hpp"
#include "armlab/scenes/arm_scene.hpp"
#include "armlab/scenes/headless_renderer.hpp"
#include "armlab/scenes/robot_pose.hpp"
#include "armlab/scenes/urdf_visuals.hpp"

namespace armlab {
namespace {

constexpr int kWidth = 480, kHeight = 360;

osg::Vec2d toPixel(const Eigen::Vector3d& p, const osg::Matrixd& view, const osg::Matrixd& projection) {
  const osg::Vec3d ndc = osg::Vec3d(p.x(), p.y(), p.z()) * view * projection;
  return {(ndc.x() + 1.0) * 0.5 * kWidth, (1.0 - (ndc.y() + 1.0) * 0.5) * kHeight};
}

TEST(UrdfScene, FlangeVisualIsDrawnWhereForwardKinematicsPutsIt) {
  std::string xml = shippedUrdfRobot("ur5e");
  const std::string flange = "<link name=\"flange\">";
  const auto at = xml.find(flange);
  ASSERT_NE(at, std::string::npos);
  // 7 cm out along the flange's z, clear of the wrist's own drum.
  xml.insert(at + flange.size(), "<visual><origin xyz=\"0 0 0.07\"/><geometry><sphere radius=\"0.035\"/></geometry>"
                                 "<material name=\"marker\"><color rgba=\"1 0 0 1\"/></material></visual>");
  const UrdfRobot robot = importUrdf(xml, {}, "ur5e with a marker");
  scenes::UrdfVisuals visuals(robot);
  EXPECT_TRUE(visuals.skippedMeshes().empty());
  scenes::ArmScene framing;  // for the camera only
  framing.setReach(1.0);
  osg::Matrixd view, projection;
  framing.frontView(kWidth, kHeight, view, projection);
  scenes::HeadlessRenderer renderer(kWidth, kHeight);
  const std::vector<Vector> poses = {(Vector(6) << 0.0, -1.2, 1.0, -0.6, 1.5, 0.0).finished(),
                                     (Vector(6) << 0.3, -0.6, -0.8, 0.4, -1.5, 0.2).finished(),
                                     (Vector(6) << -0.2, -2.0, 1.4, 0.0, 1.2, 0.0).finished()};
  for (const Vector& q : poses) {
    visuals.setPose(q);
    const scenes::RgbaImage image = renderer.render(visuals.root(), view, projection, scenes::ScenePalette::background);
    int count = 0;
    double x = 0, y = 0;
    for (int py = 0; py < image.height; ++py)
      for (int px = 0; px < image.width; ++px) {
        const std::uint8_t* p = image.at(px, py);
        if (p[0] > 100 && p[1] < 0.3 * p[0] && p[2] < 0.3 * p[0]) ++count, x += px, y += py;
      }
    if (const char* dump = std::getenv("ARMLAB_URDF_SCENE_PNG")) scenes::writePng(image, dump);
    ASSERT_GT(count, 20) << "no red marker drawn";
    const Eigen::Vector3d tip =
        (robot.base * forwardKinematics(robot.dynamics.chain(), q) * robot.tipInLastFrame * Eigen::Translation3d(0, 0, 0.07))
            .translation();
    const osg::Vec2d expected = toPixel(tip, view, projection);
    // The marker may be partly hidden by the wrist: its visible centre within a few pixels of the flange.
    EXPECT_NEAR(x / count, expected.x(), 4.0);
    EXPECT_NEAR(y / count, expected.y(), 4.0);
  }
}

TEST(UrdfScene, ChainsWithoutVisualsAreDrawnFromTheirDhFrames) {
  const SerialChainDynamics puma = makePuma560Dynamics();
  ASSERT_TRUE(scenes::canDraw(puma));
  const Vector q = (Vector(6) << 0.2, 0.5, -0.3, 0.1, 0.4, 0.0).finished();
  const scenes::ChainPose pose = scenes::robotPose(puma, q);
  EXPECT_EQ(pose.joints.size(), 6u);
  EXPECT_LT((pose.endEffector.translation() - forwardKinematics(puma.chain(), q).translation()).norm(), 1e-12);
}

}  // namespace
}  // namespace armlab
