// Surface files (touch --surface F, written by locate-surface): OpenCV FileStorage YAML with
// the thermal camera, the surface's pose and extent and an optional `mesh:` (plate.obj
// beside it is a valid one). Loaded as the app does, with the mesh it names, and the
// corners and centre of the thermal image mapped onto the surface.
#include <filesystem>

#include "app/surface_file.h"
#include "fuzz_target.h"

HANDAR_FUZZ_TARGET(surface) {
  static const bool plate_written = [] {
    handar::fuzz::WriteScratchFile("surface/plate.obj",
                                   std::string("v 0 0 0\nv 320 0 0\nv 320 240 -40\nv 0 240 -40\n"
                                               "f 1 2 3 4\n"));
    return true;
  }();
  (void)plate_written;
  const std::string path = handar::fuzz::WriteScratchFile("surface/surface.yml", data);
  handar::fuzz::ExpectAcceptedOrInputError([&] {
    const handar::SurfaceMapper mapper = handar::LoadSurface(path).Mapper();
    const cv::Size size = mapper.thermal().image_size;
    for (const cv::Point2d px : {cv::Point2d(0, 0), cv::Point2d(size.width - 1, size.height - 1),
                                 cv::Point2d((size.width - 1) / 2.0, (size.height - 1) / 2.0)}) {
      mapper.MapPixel(px);
      handar::MmPerPixelAt(mapper, px);
    }
  });
}
