#pragma once
// The visual elements of a URDF robot (boxes, cylinders, spheres; meshes through OpenSceneGraph's readers) as one
// osg node that follows the chain: each element hangs from the DH frame of its body (model/urdf_import.hpp), placed
// at base · T_0k(q) · (the element's pose). Robots without visuals are drawn from their DH geometry by ArmScene.
#include <osg/Group>
#include <osg/MatrixTransform>
#include <osg/ref_ptr>

#include "armlab/model/urdf_import.hpp"

namespace armlab::scenes {

class UrdfVisuals {
 public:
  /// Builds the geometry once. A mesh that cannot be read is left out and named in skippedMeshes().
  explicit UrdfVisuals(const UrdfRobot& robot);
  osg::Node* root() const { return root_.get(); }
  /// Moves every body to joint positions q (dof() entries; checked).
  void setPose(ConstVectorRef q);
  /// The joint positions of the last setPose.
  const Vector& pose() const { return q_; }
  /// Where body k (0 the base, k the body moved by joint k) is drawn: base · T_0k(pose()).
  osg::Matrixd frameMatrix(int k) const { return frames_.at(static_cast<std::size_t>(k))->getMatrix(); }
  const std::vector<std::string>& skippedMeshes() const { return skippedMeshes_; }

 private:
  KinematicChain chain_;
  Eigen::Isometry3d base_;
  osg::ref_ptr<osg::Group> root_;
  std::vector<osg::ref_ptr<osg::MatrixTransform>> frames_;  // 0..n
  std::vector<std::string> skippedMeshes_;
  Vector q_;
};

}  // namespace armlab::scenes
