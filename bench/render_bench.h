// Renderer benchmarks, registered with Google Benchmark (shared by bench/ and
// `handar bench`): one AR frame off-screen (OSMesa, llvmpipe on one thread) at
// 640x480, the camera frame uploaded as background, a model drawn over it and the
// colour buffer read back into a cv::Mat. Target: at most 8 ms per frame.
#pragma once

namespace handar {

// Registers render_teapot/640x480 (the textured teapot) and render_skinned_hand/640x480
// (the rigged hand, re-posed every frame), render_upright/640x480 (the teapot standing,
// seen from above as on a palm facing the camera) and the same with what the AR view
// adds: render_upright_occluded (two hands' occluder built and drawn), _shadow (contact
// shadow), _msaa4 (4x multisampling) and _all (the three); each run `repetitions` times.
void RegisterRenderBenchmarks(int repetitions);

}  // namespace handar
