// One frame of the arm scene (issue 3): moving arm and ghost, appending to the trail, rendering through OSMesa
// at the size of the window's 3D view.
#include <benchmark/benchmark.h>

#include <cmath>

#include "armlab/scenes/arm_scene.hpp"
#include "armlab/scenes/headless_renderer.hpp"

using namespace armlab::scenes;

static void BM_SceneFrame(benchmark::State& state) {
  const std::vector<double> lengths{7.75 / 8.75, 3.0 * 9.98 / (2.0 * 8.75)};
  const int width = static_cast<int>(state.range(0)), height = static_cast<int>(state.range(1));
  ArmScene scene;
  scene.setReach(lengths[0] + lengths[1]);
  HeadlessRenderer renderer(width, height);
  osg::Matrixd view, projection;
  osg::Vec3d eye, center, up;
  scene.homeView(eye, center, up);
  view.makeLookAt(eye, center, up);
  projection.makePerspective(35.0, static_cast<double>(width) / height, 0.1, 50.0);
  double t = 0;
  for (auto _ : state) {
    const Eigen::Vector2d q(0.3 + 0.5 * std::sin(t), 0.4 * std::cos(t)), qd(0.3 + 0.5 * std::sin(t + 0.1), 0.4 * std::cos(t + 0.1));
    const ChainPose actual = planarChainPose(lengths, q);
    scene.setPose(actual, planarChainPose(lengths, qd));
    scene.appendTrailPoint(actual.endEffector.translation());
    benchmark::DoNotOptimize(renderer.render(scene.root(), view, projection, ScenePalette::background));
    t += 0.016;
  }
}
BENCHMARK(BM_SceneFrame)->Args({450, 300})->Args({800, 600})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
