#pragma once
// The OpenSceneGraph scene of a serial arm (issue 3, item 3): floor grid, world axes, base, links, joints
// (cylinders for revolute joints, a sleeve and slider box for prismatic ones), end effector, a translucent ghost of
// the desired pose, and the end-effector trail. No Qt: the window embeds it through osgViewer, the CLI renders it
// through OSMesa.
#include <osg/Group>
#include <osg/Matrixd>
#include <osg/ref_ptr>

#include "armlab/scenes/chain_pose.hpp"

#include <osg/Array>

namespace osg {
class Geometry;
class MatrixTransform;
class Switch;
}  // namespace osg

namespace armlab::scenes {

/// Colours (RGBA in [0, 1]) the tests look for, shared with them so a change of palette cannot desynchronise.
struct ScenePalette {
  static constexpr float link[4] = {0.55f, 0.62f, 0.72f, 1.0f};
  static constexpr float joint[4] = {0.95f, 0.55f, 0.10f, 1.0f};
  static constexpr float endEffector[4] = {0.90f, 0.08f, 0.08f, 1.0f};
  static constexpr float ghost[4] = {0.10f, 0.85f, 0.25f, 0.35f};
  static constexpr float trail[4] = {0.95f, 0.85f, 0.10f, 1.0f};
  static constexpr float background[4] = {0.16f, 0.17f, 0.20f, 1.0f};
  static constexpr float target[4] = {0.15f, 0.80f, 1.00f, 0.45f};
};

class ArmScene {
 public:
  /// `trailCapacity`: number of end-effector positions kept in the trail (oldest dropped first).
  explicit ArmScene(int trailCapacity = 4000);
  ArmScene(const ArmScene&) = delete;
  ArmScene& operator=(const ArmScene&) = delete;
  ~ArmScene();

  osg::Node* root() const { return root_.get(); }

  /// Moves the arm to `actual` and the ghost to `desired`. The geometry is rebuilt when the chain's joint count or
  /// types change, otherwise only transforms move (cheap enough for every frame).
  void setPose(const ChainPose& actual, const ChainPose& desired);
  /// Appends the current end-effector position to the trail.
  void appendTrailPoint(const Eigen::Vector3d& p_WE);
  void clearTrail();
  void setGhostVisible(bool visible);
  void setTrailVisible(bool visible);
  /// The IK target marker (a sphere with a vertical line down to the floor, to read its height) at p_WT.
  void setTargetMarker(const Eigen::Vector3d& p_WT);
  void setTargetVisible(bool visible);
  bool targetVisible() const;
  /// Draws `body` (e.g. a URDF robot's own visuals, urdf_visuals.hpp, posed by its owner) instead of the arm's
  /// cylinders; the ghost, the trail and the target stay. nullptr: back to the cylinders.
  void setRobotBody(osg::Node* body);
  /// Sizes the grid, axes and drawing radii to a chain of this reach (m).
  void setReach(double reach);
  double reach() const { return reach_; }
  int trailSize() const;

  /// A front view of the x–z plane (looking along +y) that frames a chain of the scene's reach, for a w×h image.
  void frontView(int width, int height, osg::Matrixd& view, osg::Matrixd& projection) const;
  /// A perspective three-quarter view, the window's starting camera.
  void homeView(osg::Vec3d& eye, osg::Vec3d& center, osg::Vec3d& up) const { homeViewForReach(reach_, eye, center, up); }
  /// The same view for a scene sized to `reach` (for a camera kept apart from the scene, as the window's is).
  static void homeViewForReach(double reach, osg::Vec3d& eye, osg::Vec3d& center, osg::Vec3d& up);

 private:
  struct ChainNodes;
  void rebuildChain(ChainNodes& nodes, const ChainPose& pose, const float colourOverride[4]);
  void placeChain(ChainNodes& nodes, const ChainPose& pose);
  void rebuildFloor();

  osg::ref_ptr<osg::Group> root_;
  osg::ref_ptr<osg::Group> floor_;
  osg::ref_ptr<osg::Switch> ghostSwitch_;
  osg::ref_ptr<osg::Switch> trailSwitch_;
  osg::ref_ptr<osg::Switch> targetSwitch_;
  osg::ref_ptr<osg::MatrixTransform> targetSphere_;
  osg::ref_ptr<osg::Vec3Array> targetDropLine_;
  osg::ref_ptr<osg::Geometry> targetDropGeometry_;
  Eigen::Vector3d p_WT_ = Eigen::Vector3d::Zero();
  osg::ref_ptr<osg::Geometry> trail_;
  osg::ref_ptr<osg::Vec3Array> trailVertices_;
  ChainNodes* arm_;
  ChainNodes* ghost_;
  osg::ref_ptr<osg::Group> robotBody_;
  int trailCapacity_;
  int trailHead_ = 0;
  int trailCount_ = 0;
  double reach_ = 2.6;
};

}  // namespace armlab::scenes
