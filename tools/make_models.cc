// Writes the generated test models (src/synth/test_models.h) into a folder, by default
// assets/models/ of the source tree: `handar_make_models [DIR]`.
#include <iostream>

#include "core/errors.h"
#include "core/paths.h"
#include "render/gltf_writer.h"
#include "synth/test_models.h"

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : handar::DataPath("assets/models");
  try {
    handar::SaveGlb(handar::MakeTeapotModel(), dir + "/teapot.glb");
    handar::SaveGlb(handar::MakePanelsModel(), dir + "/panels.glb");
  } catch (const handar::Error& e) {
    std::cerr << "handar_make_models: error: " << e.what() << "\n";
    return static_cast<int>(e.code());
  }
  std::cout << "wrote " << dir << "/teapot.glb, " << dir << "/panels.glb\n";
  return 0;
}
