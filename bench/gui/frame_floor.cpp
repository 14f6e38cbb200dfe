// The machine's floor for "no frame over 16 ms": a frame of fixed CPU work (calibrated to the workbench's median
// frame, ~3 ms) every 16.7 ms, timed exactly as the workbench's benchmark times a frame (steady clock around the
// work, wake-up latency excluded), with no Qt, no X server and no other thread of ours. Frames over 16 ms here are
// the machine's (host scheduling, other processes), not the work's: the work is the same every frame.
//
//   build/bench/gui/armlab_frame_floor [seconds = 600] [work_ms = 3]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

volatile double gFactor = 0.9999999;  // read at run time, so the compiler cannot evaluate the chain

// A dependent floating-point chain: the same instructions every call, no memory traffic.
double work(long iterations) {
  const double factor = gFactor;
  double x = 1.0;
  for (long i = 0; i < iterations; ++i) x = x * factor + 1e-7;
  return x;
}

double milliseconds(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 600.0;
  const double workMs = argc > 2 ? std::atof(argv[2]) : 3.0;
  if (!(seconds > 0) || !(workMs > 0) || workMs > 15) {
    std::fprintf(stderr, "usage: armlab_frame_floor [seconds > 0] [work_ms in (0, 15]]\n");
    return 2;
  }
  // Calibrate: the median of 21 timed runs of a million iterations.
  std::vector<double> probe;
  volatile double sink = 0;
  for (int i = 0; i < 21; ++i) {
    const auto start = Clock::now();
    sink = sink + work(1000000);
    probe.push_back(milliseconds(Clock::now() - start));
  }
  std::nth_element(probe.begin(), probe.begin() + 10, probe.end());
  const long iterations = static_cast<long>(1e6 * workMs / probe[10]);

  std::vector<double> frames;
  frames.reserve(static_cast<std::size_t>(seconds * 60 + 10));
  const auto period = std::chrono::microseconds(16667);
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  auto next = Clock::now();
  while (Clock::now() < end) {
    next += period;
    const auto start = Clock::now();
    sink = sink + work(iterations);
    frames.push_back(milliseconds(Clock::now() - start));
    std::this_thread::sleep_until(next);
  }
  std::vector<double> sorted = frames;
  std::sort(sorted.begin(), sorted.end());
  const auto at = [&](double q) { return sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))]; };
  const auto over = [&](double ms) { return std::count_if(frames.begin(), frames.end(), [ms](double f) { return f > ms; }); };
  std::printf("frames %zu of %.2f ms work: median %.2f, p99 %.2f, p99.9 %.2f, max %.2f ms; over 8 ms %ld, over 16 ms %ld\n",
              frames.size(), workMs, at(0.5), at(0.99), at(0.999), sorted.back(), over(8.0), over(16.0));
  return 0;
}
