#include "armlab/scenes/urdf_visuals.hpp"

#include <osg/Geode>
#include <osg/Material>
#include <osg/ShapeDrawable>
#include <osgDB/ReadFile>

namespace armlab::scenes {

namespace {

osg::Matrixd toOsg(const Eigen::Isometry3d& pose) {
  osg::Matrixd m;
  // OSG stores the transpose (row vectors): m(row, col) = pose(col, row).
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = pose.matrix()(c, r);
  return m;
}

osg::Node* shapeNode(const UrdfVisual& visual) {
  osg::Shape* shape = nullptr;
  switch (visual.shape) {
    case UrdfVisual::Shape::box:
      shape = new osg::Box(osg::Vec3(), visual.size.x(), visual.size.y(), visual.size.z());
      break;
    case UrdfVisual::Shape::cylinder:  // URDF's cylinder axis is z, as OSG's
      shape = new osg::Cylinder(osg::Vec3(), visual.size.x(), visual.size.z());
      break;
    case UrdfVisual::Shape::sphere:
      shape = new osg::Sphere(osg::Vec3(), visual.size.x());
      break;
    case UrdfVisual::Shape::mesh:
      return nullptr;
  }
  auto drawable = new osg::ShapeDrawable(shape);
  drawable->setColor(osg::Vec4(visual.colour[0], visual.colour[1], visual.colour[2], visual.colour[3]));
  auto geode = new osg::Geode;
  geode->addDrawable(drawable);
  return geode;
}

}  // namespace

UrdfVisuals::UrdfVisuals(const UrdfRobot& robot)
    : chain_(robot.dynamics.chain()), base_(robot.base), root_(new osg::Group) {
  for (int k = 0; k <= chain_.dof(); ++k) {
    frames_.push_back(new osg::MatrixTransform);
    root_->addChild(frames_.back());
  }
  auto material = new osg::Material;
  material->setColorMode(osg::Material::AMBIENT_AND_DIFFUSE);
  root_->getOrCreateStateSet()->setAttributeAndModes(material);
  for (const UrdfVisual& visual : robot.visuals) {
    osg::ref_ptr<osg::Node> node = shapeNode(visual);
    if (visual.shape == UrdfVisual::Shape::mesh) {
      node = osgDB::readRefNodeFile(visual.meshFile);  // STL, OBJ, DAE… whatever OSG's plugins read
      if (!node) {
        skippedMeshes_.push_back(visual.meshFile);
        continue;
      }
      auto scaled = new osg::MatrixTransform(
          osg::Matrixd::scale(visual.meshScale.x(), visual.meshScale.y(), visual.meshScale.z()));
      scaled->addChild(node);
      scaled->getOrCreateStateSet()->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
      node = scaled;
    }
    auto placed = new osg::MatrixTransform(toOsg(visual.pose));
    placed->addChild(node);
    frames_[static_cast<std::size_t>(visual.frame)]->addChild(placed);
  }
  setPose(Vector::Zero(chain_.dof()));
}

void UrdfVisuals::setPose(ConstVectorRef q) {
  const std::vector<armlab::JointFrame> frames = jointFrames(chain_, q);
  q_ = q;
  for (std::size_t k = 0; k < frames.size(); ++k) frames_[k]->setMatrix(toOsg(base_ * frames[k].pose));
}

}  // namespace armlab::scenes
