#include "armlab/scenes/headless_renderer.hpp"

#include <GL/osmesa.h>

#include <cstring>
#include <sstream>
#include <stdexcept>

#include <osg/Image>
#include <osgDB/ReaderWriter>
#include <osgDB/Registry>

#include "armlab/util/atomic_file.hpp"
#include <osgViewer/Viewer>

namespace armlab::scenes {

struct HeadlessRenderer::Impl {
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> buffer;
  osg::ref_ptr<osgViewer::Viewer> viewer;
};

HeadlessRenderer::HeadlessRenderer(int width, int height) : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192)
    throw std::runtime_error("render: image size " + std::to_string(width) + "×" + std::to_string(height) +
                             " is outside 1…8192");
  impl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!impl_->context) throw std::runtime_error("render: could not create an OSMesa context");
  impl_->buffer.assign(4 * static_cast<std::size_t>(width) * height, 0);
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(impl_->context);
    throw std::runtime_error("render: OSMesaMakeCurrent failed");
  }
  impl_->viewer = new osgViewer::Viewer;
  impl_->viewer->setThreadingModel(osgViewer::Viewer::SingleThreaded);
  impl_->viewer->setUpViewerAsEmbeddedInWindow(0, 0, width, height);
  impl_->viewer->getCamera()->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
}

HeadlessRenderer::~HeadlessRenderer() {
  impl_->viewer = nullptr;
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

RgbaImage HeadlessRenderer::render(osg::Node* scene, const osg::Matrixd& view, const osg::Matrixd& projection,
                                   const float background[4]) {
  OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_);
  osgViewer::Viewer& viewer = *impl_->viewer;
  if (viewer.getSceneData() != scene) viewer.setSceneData(scene);
  osg::Camera* camera = viewer.getCamera();
  camera->setClearColor(osg::Vec4(background[0], background[1], background[2], background[3]));
  camera->setViewMatrix(view);
  camera->setProjectionMatrix(projection);
  viewer.frame();
  glFinish();
  RgbaImage image;
  image.width = width_;
  image.height = height_;
  image.pixels.resize(impl_->buffer.size());
  // OSMesa rows run bottom-up (as in osg::Image); flip to top-down.
  const std::size_t stride = 4 * static_cast<std::size_t>(width_);
  for (int y = 0; y < height_; ++y)
    std::memcpy(&image.pixels[static_cast<std::size_t>(y) * stride],
                &impl_->buffer[static_cast<std::size_t>(height_ - 1 - y) * stride], stride);
  return image;
}

void writePng(const RgbaImage& image, const std::string& path) {
  osg::ref_ptr<osg::Image> osgImage = new osg::Image;
  osgImage->allocateImage(image.width, image.height, 1, GL_RGBA, GL_UNSIGNED_BYTE);
  const std::size_t stride = 4 * static_cast<std::size_t>(image.width);
  for (int y = 0; y < image.height; ++y)  // osg::Image is bottom-up
    std::memcpy(osgImage->data(0, static_cast<unsigned>(image.height - 1 - y)),
                &image.pixels[static_cast<std::size_t>(y) * stride], stride);
  // Encoded in memory first: osgDB::writeImageFile(image, path) reports success when the disk fills (libpng's
  // writes are unchecked), so the bytes go through the checked, atomic writer instead.
  osgDB::ReaderWriter* png = osgDB::Registry::instance()->getReaderWriterForExtension("png");
  if (!png) throw std::runtime_error("render: OpenSceneGraph's PNG plugin (osgdb_png) is not installed");
  std::ostringstream encoded(std::ios::binary);
  const osgDB::ReaderWriter::WriteResult result = png->writeImage(*osgImage, encoded);
  if (!result.success() || encoded.str().empty())
    throw std::runtime_error("render: the PNG encoder failed" + (result.message().empty() ? std::string() : ": " + result.message()));
  const std::string bytes = encoded.str();
  writeFileAtomically(path, [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

}  // namespace armlab::scenes
