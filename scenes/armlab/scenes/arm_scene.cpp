#include "armlab/scenes/arm_scene.hpp"

#include <algorithm>
#include <cmath>

#include <osg/BlendFunc>
#include <osg/Depth>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/LineWidth>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/ShapeDrawable>
#include <osg/Switch>

namespace armlab::scenes {

namespace {

osg::Vec4 toVec4(const float rgba[4]) { return {rgba[0], rgba[1], rgba[2], rgba[3]}; }

osg::Matrixd toOsg(const Eigen::Isometry3d& X) {
  // OSG multiplies row vectors (v' = v M), so its matrix is the transpose of the column-vector homogeneous matrix.
  osg::Matrixd m;
  const Eigen::Matrix4d h = X.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(c, r) = h(r, c);
  return m;
}

// A transform placing a unit shape (built around the local z axis) of `drawable` under `parent`.
osg::ref_ptr<osg::MatrixTransform> addShape(osg::Group* parent, osg::Shape* shape, const osg::Vec4& colour) {
  auto drawable = new osg::ShapeDrawable(shape);
  drawable->setColor(colour);
  auto geode = new osg::Geode;
  geode->addDrawable(drawable);
  osg::ref_ptr<osg::MatrixTransform> transform = new osg::MatrixTransform;
  transform->addChild(geode);
  parent->addChild(transform);
  return transform;
}

// Unit cylinder from z = 0 to z = 1, radius 1.
osg::Shape* unitCylinder() { return new osg::Cylinder(osg::Vec3(0, 0, 0.5f), 1.0f, 1.0f); }
// Unit cylinder centred on the origin along z, radius 1, height 1.
osg::Shape* centredCylinder() { return new osg::Cylinder(osg::Vec3(0, 0, 0), 1.0f, 1.0f); }

// Rotation taking +z onto `direction` (unit).
Eigen::Matrix3d zOnto(const Eigen::Vector3d& direction) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), direction).toRotationMatrix();
}

osg::ref_ptr<osg::Geometry> lineGeometry(osg::Vec3Array* vertices, osg::Vec4Array* colours, GLenum mode) {
  osg::ref_ptr<osg::Geometry> geometry = new osg::Geometry;
  geometry->setVertexArray(vertices);
  geometry->setColorArray(colours, colours->size() == 1 ? osg::Array::BIND_OVERALL : osg::Array::BIND_PER_VERTEX);
  geometry->addPrimitiveSet(new osg::DrawArrays(mode, 0, static_cast<GLsizei>(vertices->size())));
  geometry->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF | osg::StateAttribute::PROTECTED);
  return geometry;
}

}  // namespace

struct ArmScene::ChainNodes {
  osg::ref_ptr<osg::Group> group = new osg::Group;
  std::vector<JointType> types;
  std::vector<osg::ref_ptr<osg::MatrixTransform>> joints;   // one per joint
  std::vector<osg::ref_ptr<osg::MatrixTransform>> links;    // joint i origin → joint i+1 origin / end effector
  osg::ref_ptr<osg::MatrixTransform> base;
  osg::ref_ptr<osg::MatrixTransform> endEffector;
  double radius = 0.05;
};

ArmScene::ArmScene(int trailCapacity)
    : root_(new osg::Group), floor_(new osg::Group), ghostSwitch_(new osg::Switch), trailSwitch_(new osg::Switch),
      targetSwitch_(new osg::Switch),
      arm_(new ChainNodes), ghost_(new ChainNodes), trailCapacity_(std::max(2, trailCapacity)) {
  osg::StateSet* state = root_->getOrCreateStateSet();
  // Links are unit shapes scaled per frame: renormalise so lighting stays right.
  state->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
  auto material = new osg::Material;
  material->setColorMode(osg::Material::AMBIENT_AND_DIFFUSE);
  material->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.25f, 0.25f, 0.25f, 1));
  material->setShininess(osg::Material::FRONT_AND_BACK, 32);
  state->setAttributeAndModes(material, osg::StateAttribute::ON);

  root_->addChild(floor_);
  root_->addChild(arm_->group);
  robotBody_ = new osg::Group;
  root_->addChild(robotBody_);
  ghostSwitch_->addChild(ghost_->group, true);
  root_->addChild(ghostSwitch_);

  // The ghost is drawn after the opaque arm, blended, without writing depth, so the arm shows through it.
  osg::StateSet* ghostState = ghost_->group->getOrCreateStateSet();
  ghostState->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA), osg::StateAttribute::ON);
  ghostState->setAttributeAndModes(new osg::Depth(osg::Depth::LESS, 0.0, 1.0, false), osg::StateAttribute::ON);
  ghostState->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);

  trailVertices_ = new osg::Vec3Array;
  trailVertices_->reserve(static_cast<std::size_t>(trailCapacity_));
  auto trailColour = new osg::Vec4Array;
  trailColour->push_back(toVec4(ScenePalette::trail));
  trail_ = lineGeometry(trailVertices_.get(), trailColour, GL_LINE_STRIP);
  trail_->setUseDisplayList(false);
  trail_->setDataVariance(osg::Object::DYNAMIC);
  trail_->getOrCreateStateSet()->setAttributeAndModes(new osg::LineWidth(2.0f), osg::StateAttribute::ON);
  auto trailGeode = new osg::Geode;
  trailGeode->addDrawable(trail_);
  trailSwitch_->addChild(trailGeode, true);
  root_->addChild(trailSwitch_);

  // The target: a translucent shell larger than the end effector, so the tip shows inside it once it arrives.
  auto targetGroup = new osg::Group;
  targetSphere_ = addShape(targetGroup, new osg::Sphere(osg::Vec3(), 1.0f), toVec4(ScenePalette::target));
  osg::StateSet* targetState = targetSphere_->getOrCreateStateSet();
  targetState->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA), osg::StateAttribute::ON);
  targetState->setAttributeAndModes(new osg::Depth(osg::Depth::LESS, 0.0, 1.0, false), osg::StateAttribute::ON);
  targetState->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
  targetDropLine_ = new osg::Vec3Array(2);
  auto targetColour = new osg::Vec4Array;
  targetColour->push_back(toVec4(ScenePalette::target));
  targetDropGeometry_ = lineGeometry(targetDropLine_.get(), targetColour, GL_LINES);
  targetDropGeometry_->setUseDisplayList(false);
  targetDropGeometry_->setDataVariance(osg::Object::DYNAMIC);
  auto dropGeode = new osg::Geode;
  dropGeode->addDrawable(targetDropGeometry_);
  targetGroup->addChild(dropGeode);
  targetSwitch_->addChild(targetGroup, false);
  root_->addChild(targetSwitch_);
  rebuildFloor();
}

ArmScene::~ArmScene() {
  delete arm_;
  delete ghost_;
}

void ArmScene::setReach(double reach) {
  if (!(reach > 0.0) || reach == reach_) return;
  reach_ = reach;
  rebuildFloor();
  arm_->types.clear();  // radii depend on the reach: rebuild at the next setPose
  ghost_->types.clear();
  setTargetMarker(p_WT_);  // its size and drop line follow the reach
}

void ArmScene::rebuildFloor() {
  floor_->removeChildren(0, floor_->getNumChildren());
  const double floorZ = -1.05 * reach_;
  const double half = 1.3 * reach_;
  // About six grid cells per reach, on a 1-2-5 step.
  const double raw = reach_ / 6.0, decade = std::pow(10.0, std::floor(std::log10(raw)));
  const double spacing = raw / decade < 2.0 ? decade : raw / decade < 5.0 ? 2.0 * decade : 5.0 * decade;
  auto vertices = new osg::Vec3Array;
  const int lines = static_cast<int>(half / spacing);
  for (int i = -lines; i <= lines; ++i) {
    const float c = static_cast<float>(i * spacing);
    vertices->push_back(osg::Vec3(c, -half, floorZ));
    vertices->push_back(osg::Vec3(c, half, floorZ));
    vertices->push_back(osg::Vec3(-half, c, floorZ));
    vertices->push_back(osg::Vec3(half, c, floorZ));
  }
  auto gridColour = new osg::Vec4Array;
  gridColour->push_back(osg::Vec4(0.42f, 0.44f, 0.48f, 1.0f));
  auto geode = new osg::Geode;
  geode->addDrawable(lineGeometry(vertices, gridColour, GL_LINES));

  // World axes on the floor beside the pedestal (which would hide z): x red, y green, z blue.
  const float axis = static_cast<float>(0.35 * reach_);
  const osg::Vec3 o(static_cast<float>(-0.8 * reach_), static_cast<float>(-0.8 * reach_), static_cast<float>(floorZ) + 0.002f);
  auto axisVertices = new osg::Vec3Array;
  auto axisColours = new osg::Vec4Array;
  const osg::Vec3 directions[3] = {{axis, 0, 0}, {0, axis, 0}, {0, 0, axis}};
  const osg::Vec4 colours[3] = {{1, 0.2f, 0.2f, 1}, {0.2f, 1, 0.2f, 1}, {0.3f, 0.5f, 1, 1}};
  for (int i = 0; i < 3; ++i) {
    axisVertices->push_back(o);
    axisVertices->push_back(o + directions[i]);
    axisColours->push_back(colours[i]);
    axisColours->push_back(colours[i]);
  }
  auto axes = lineGeometry(axisVertices, axisColours, GL_LINES);
  axes->getOrCreateStateSet()->setAttributeAndModes(new osg::LineWidth(3.0f), osg::StateAttribute::ON);
  geode->addDrawable(axes);
  floor_->addChild(geode);

  // Pedestal from the floor up to the base joint.
  const float radius = static_cast<float>(0.06 * reach_);
  auto pedestal = addShape(floor_.get(), unitCylinder(), osg::Vec4(0.35f, 0.36f, 0.40f, 1));
  pedestal->setMatrix(osg::Matrixd::scale(radius, radius, -floorZ) * osg::Matrixd::translate(0, 0, floorZ));
}

void ArmScene::setRobotBody(osg::Node* body) {
  robotBody_->removeChildren(0, robotBody_->getNumChildren());
  if (body != nullptr) robotBody_->addChild(body);
  arm_->group->setNodeMask(body != nullptr ? 0u : ~0u);
}

void ArmScene::rebuildChain(ChainNodes& nodes, const ChainPose& pose, const float colourOverride[4]) {
  nodes.group->removeChildren(0, nodes.group->getNumChildren());
  nodes.joints.clear();
  nodes.links.clear();
  nodes.types.clear();
  nodes.radius = 0.03 * reach_;
  const auto colour = [&](const float rgba[4]) { return toVec4(colourOverride ? colourOverride : rgba); };
  nodes.base = addShape(nodes.group.get(), new osg::Box(osg::Vec3(0, 0, 0), 1.0f), colour(ScenePalette::link));
  for (const auto& joint : pose.joints) {
    nodes.types.push_back(joint.type);
    osg::Shape* shape = joint.type == JointType::Revolute ? centredCylinder()
                                                          : static_cast<osg::Shape*>(new osg::Box(osg::Vec3(), 1.0f));
    nodes.joints.push_back(addShape(nodes.group.get(), shape, colour(ScenePalette::joint)));
    nodes.links.push_back(addShape(nodes.group.get(), unitCylinder(), colour(ScenePalette::link)));
  }
  nodes.endEffector = addShape(nodes.group.get(), new osg::Sphere(osg::Vec3(), 1.0f), colour(ScenePalette::endEffector));
}

void ArmScene::placeChain(ChainNodes& nodes, const ChainPose& pose) {
  const double r = nodes.radius;
  nodes.base->setMatrix(osg::Matrixd::scale(3.2 * r, 3.2 * r, 1.2 * r) * toOsg(pose.base));
  for (std::size_t i = 0; i < pose.joints.size(); ++i) {
    const JointFrame& joint = pose.joints[i];
    if (joint.type == JointType::Revolute) {
      nodes.joints[i]->setMatrix(osg::Matrixd::scale(1.6 * r, 1.6 * r, 3.0 * r) * toOsg(joint.pose));
    } else {
      // A prismatic joint is drawn as a square sleeve along its axis; the slider is the link entering it.
      nodes.joints[i]->setMatrix(osg::Matrixd::scale(2.4 * r, 2.4 * r, 6.0 * r) * toOsg(joint.pose));
    }
    const Eigen::Vector3d from = joint.pose.translation();
    const Eigen::Vector3d to = i + 1 < pose.joints.size() ? pose.joints[i + 1].pose.translation()
                                                          : pose.endEffector.translation();
    const Eigen::Vector3d segment = to - from;
    const double length = segment.norm();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = from;
    if (length > 1e-9) X.linear() = zOnto(segment / length);
    const bool nextIsPrismatic = i + 1 < pose.joints.size() && pose.joints[i + 1].type == JointType::Prismatic;
    const double linkRadius = nextIsPrismatic ? 0.6 * r : r;
    nodes.links[i]->setMatrix(osg::Matrixd::scale(linkRadius, linkRadius, std::max(length, 1e-6)) * toOsg(X));
  }
  Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
  tip.translation() = pose.endEffector.translation();
  nodes.endEffector->setMatrix(osg::Matrixd::scale(1.7 * r, 1.7 * r, 1.7 * r) * toOsg(tip));
}

void ArmScene::setPose(const ChainPose& actual, const ChainPose& desired) {
  const auto typesOf = [](const ChainPose& pose) {
    std::vector<JointType> types;
    for (const auto& joint : pose.joints) types.push_back(joint.type);
    return types;
  };
  if (typesOf(actual) != arm_->types || arm_->joints.empty()) rebuildChain(*arm_, actual, nullptr);
  if (typesOf(desired) != ghost_->types || ghost_->joints.empty()) rebuildChain(*ghost_, desired, ScenePalette::ghost);
  placeChain(*arm_, actual);
  placeChain(*ghost_, desired);
}

void ArmScene::appendTrailPoint(const Eigen::Vector3d& p_WE) {
  auto& v = *trailVertices_;
  if (static_cast<int>(v.size()) >= trailCapacity_) {
    // Drop the oldest quarter at once, so appending stays amortised O(1).
    v.erase(v.begin(), v.begin() + trailCapacity_ / 4);
  }
  v.push_back(osg::Vec3(static_cast<float>(p_WE.x()), static_cast<float>(p_WE.y()), static_cast<float>(p_WE.z())));
  trailVertices_->dirty();
  static_cast<osg::DrawArrays*>(trail_->getPrimitiveSet(0))->setCount(static_cast<GLsizei>(v.size()));
  trail_->dirtyBound();
}

void ArmScene::clearTrail() {
  trailVertices_->clear();
  trailVertices_->dirty();
  static_cast<osg::DrawArrays*>(trail_->getPrimitiveSet(0))->setCount(0);
  trail_->dirtyBound();
}

int ArmScene::trailSize() const { return static_cast<int>(trailVertices_->size()); }

void ArmScene::setTargetMarker(const Eigen::Vector3d& p_WT) {
  p_WT_ = p_WT;
  const double r = 0.08 * reach_;  // the end effector's sphere is 0.051 reach
  targetSphere_->setMatrix(osg::Matrixd::scale(r, r, r) * osg::Matrixd::translate(p_WT.x(), p_WT.y(), p_WT.z()));
  const auto x = static_cast<float>(p_WT.x()), y = static_cast<float>(p_WT.y());
  (*targetDropLine_)[0] = osg::Vec3(x, y, static_cast<float>(p_WT.z()));
  (*targetDropLine_)[1] = osg::Vec3(x, y, static_cast<float>(-1.05 * reach_));  // the floor (rebuildFloor)
  targetDropLine_->dirty();
  targetDropGeometry_->dirtyBound();
}

void ArmScene::setTargetVisible(bool visible) { targetSwitch_->setValue(0, visible); }
bool ArmScene::targetVisible() const { return targetSwitch_->getValue(0); }

void ArmScene::setGhostVisible(bool visible) { ghostSwitch_->setValue(0, visible); }
void ArmScene::setTrailVisible(bool visible) { trailSwitch_->setValue(0, visible); }

void ArmScene::frontView(int width, int height, osg::Matrixd& view, osg::Matrixd& projection) const {
  const double half = 1.15 * reach_;
  const double aspect = static_cast<double>(width) / std::max(1, height);
  view.makeLookAt(osg::Vec3d(0, -4.0 * reach_, 0), osg::Vec3d(0, 0, 0), osg::Vec3d(0, 0, 1));
  projection.makeOrtho(-half * std::max(1.0, aspect), half * std::max(1.0, aspect), -half / std::min(1.0, aspect),
                       half / std::min(1.0, aspect), 0.1 * reach_, 10.0 * reach_);
}

void ArmScene::homeViewForReach(double reach, osg::Vec3d& eye, osg::Vec3d& center, osg::Vec3d& up) {
  // Far enough that the whole reach (a sphere of radius `reach` round the base) and the floor fit a 35° view.
  center = osg::Vec3d(0.2 * reach, 0, -0.3 * reach);
  eye = center + osg::Vec3d(0.45, -1.0, 0.32) * (3.9 * reach);
  up = osg::Vec3d(0, 0, 1);
}

}  // namespace armlab::scenes
