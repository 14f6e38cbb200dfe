#pragma once
// Off-screen rendering of an OSG scene through OSMesa (no X server, no GPU). Link only from executables that do
// not link Qt GUI or libGL ahead of libOSMesa (stack-notes).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <osg/Matrixd>
#include <osg/Node>

namespace armlab::scenes {

/// An RGBA8 image, rows top to bottom.
struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< 4·width·height bytes
  const std::uint8_t* at(int x, int y) const { return &pixels[4 * (static_cast<std::size_t>(y) * width + x)]; }
};

class HeadlessRenderer {
 public:
  /// Creates the OSMesa context; throws std::runtime_error naming the cause if OSMesa is unavailable.
  HeadlessRenderer(int width, int height);
  ~HeadlessRenderer();
  HeadlessRenderer(const HeadlessRenderer&) = delete;
  HeadlessRenderer& operator=(const HeadlessRenderer&) = delete;

  /// Renders `scene` with the given view and projection (OSG conventions) on `background` (RGBA 0..1).
  RgbaImage render(osg::Node* scene, const osg::Matrixd& view, const osg::Matrixd& projection,
                   const float background[4]);
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_;
  int height_;
};

/// Writes `image` as PNG through OSG's png plugin, atomically; throws OutputError naming the path when the file
/// cannot be written (the old file stays), std::runtime_error when the encoder is missing or fails.
void writePng(const RgbaImage& image, const std::string& path);

}  // namespace armlab::scenes
