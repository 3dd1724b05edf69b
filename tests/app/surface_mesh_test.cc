// Surfaces from mesh files against exact answers: a sheet bent along a line, loaded from an
// OBJ and from the same mesh saved as .glb, maps a thermal pixel onto the point of the bent
// part the pixel's ray meets (computed by hand), where the plane would put it millimetres
// away; `handar touch --surface-mesh` reports a simulated touch on a raised box top at its
// ray's hit; a bad mesh file is one error line and exit 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/surface_file.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "render/gltf_writer.h"
#include "render/obj_model.h"
#include "thermal/surface_mapper.h"

#ifndef HANDAR_BINARY
#error "HANDAR_BINARY must be defined by the build (tests/CMakeLists.txt)"
#endif

namespace handar {
namespace {
namespace fs = std::filesystem;

fs::path TestDir() {
  const fs::path dir =
      fs::temp_directory_path() /
      ("handar_surface_mesh_" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
       std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

// Flat for x in [0, 100], then rising toward the camera (z = -(x - 100), 45 degrees) up to
// x = 200; y from 0 to 150. Surface z points into the surface, so -z is toward the camera.
const char kBentSheetObj[] =
    "# a sheet bent along x = 100\n"
    "v 0 0 0\nv 100 0 0\nv 200 0 -100\nv 0 150 0\nv 100 150 0\nv 200 150 -100\n"
    "f 1 2 5 4\nf 2 3 6 5\n";

// A thermal camera looking straight at the sheet from 400 mm over (100, 75).
SurfaceMapper BentSheetMapper(const SurfaceMesh& mesh) {
  CameraModel thermal;
  thermal.image_size = {160, 120};
  thermal.camera_matrix = cv::Matx33d(200, 0, 79.5, 0, 200, 59.5, 0, 0, 1);
  SurfaceMapper mapper(thermal, mesh);
  mapper.SetSurfacePose({cv::Matx33d::eye(), {-100, -75, 400}});
  return mapper;
}

void ExpectBentSheetHits(const SurfaceMesh& mesh) {
  const SurfaceMapper mapper = BentSheetMapper(mesh);
  // (150, 60, -50) on the bent part is (50, -15, 350) in the camera: pixel
  // (79.5 + 200 * 50 / 350, 59.5 - 200 * 15 / 350).
  const auto bent = mapper.MapPixel({79.5 + 200.0 * 50 / 350, 59.5 - 200.0 * 15 / 350});
  ASSERT_TRUE(bent);
  EXPECT_LT(cv::norm(bent->point_mm - cv::Vec3d(150, 60, -50)), 1e-6) << bent->point_mm;
  EXPECT_NEAR(bent->distance_mm, std::sqrt(50.0 * 50 + 15 * 15 + 350 * 350), 1e-6);
  // (40, 100, 0) on the flat part: (-60, 25, 400), pixel (79.5 - 30, 59.5 + 12.5).
  const auto flat = mapper.MapPixel({49.5, 72});
  ASSERT_TRUE(flat);
  EXPECT_LT(cv::norm(flat->point_mm - cv::Vec3d(40, 100, 0)), 1e-6) << flat->point_mm;
  // Past the sheet's edge the ray meets nothing.
  EXPECT_FALSE(mapper.MapPixel({5, 5}));
}

TEST(SurfaceMesh, TouchOnABentSheetLandsOnTheHitPointFromObjAndGlb) {
  const fs::path dir = TestDir();
  std::ofstream(dir / "sheet.obj") << kBentSheetObj;
  const SurfaceMesh from_obj = LoadSurfaceMesh((dir / "sheet.obj").string());
  EXPECT_EQ(from_obj.triangles.size(), 4u);
  ExpectBentSheetHits(from_obj);
  SaveGlb(LoadObj((dir / "sheet.obj").string()), (dir / "sheet.glb").string());
  ExpectBentSheetHits(LoadSurfaceMesh((dir / "sheet.glb").string()));
  // The plane under the same pixel: the ray continued to z = 0, 400 / 350 as far out.
  const SurfaceMapper plane = BentSheetMapper(PlaneMesh({0, 0, 200, 150}));
  const auto on_plane = plane.MapPixel({79.5 + 200.0 * 50 / 350, 59.5 - 200.0 * 15 / 350});
  ASSERT_TRUE(on_plane);
  EXPECT_NEAR(on_plane->point_mm[0], 100 + 50.0 * 400 / 350, 1e-6);
  fs::remove_all(dir);
}

TEST(SurfaceMesh, SurfaceFileNamesItsMeshRelativeToItself) {
  const fs::path dir = TestDir();
  fs::create_directories(dir / "meshes");
  std::ofstream(dir / "meshes" / "sheet.obj") << kBentSheetObj;
  SurfaceMapping mapping;
  mapping.thermal = BentSheetMapper({}).thermal();
  mapping.surface_to_thermal = {cv::Matx33d::eye(), {-100, -75, 400}};
  mapping.plane_mm = {0, 0, 200, 150};
  mapping.surface_to_visible = RigidPose{cv::Matx33d::eye(), {1, 2, 300}};
  mapping.mesh_file = "meshes/sheet.obj";
  WriteFileAtomically((dir / "surface.yml").string(), SurfaceMappingYaml(mapping));
  const SurfaceMapping back = LoadSurface((dir / "surface.yml").string());
  EXPECT_EQ(fs::path(back.mesh_file), dir / "meshes" / "sheet.obj");
  ASSERT_TRUE(back.surface_to_visible);
  EXPECT_LT(cv::norm(back.surface_to_visible->translation - cv::Vec3d(1, 2, 300)), 1e-9);
  ExpectBentSheetHits(back.mesh);
  const auto bent = back.Mapper().MapPixel({79.5 + 200.0 * 50 / 350, 59.5 - 200.0 * 15 / 350});
  ASSERT_TRUE(bent);
  EXPECT_LT(cv::norm(bent->point_mm - cv::Vec3d(150, 60, -50)), 1e-6);
  // A named mesh that is missing or broken is an InputError naming it.
  fs::remove(dir / "meshes" / "sheet.obj");
  try {
    LoadSurface((dir / "surface.yml").string());
    ADD_FAILURE() << "no error for a missing mesh";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find("sheet.obj"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SurfaceMesh, TouchCommandMapsOntoTheMeshAndRejectsABadMesh) {
  const fs::path dir = TestDir();
  const auto run = [&](const std::string& args, std::string* out, std::string* err) {
    const std::string command = std::string(HANDAR_BINARY) + " " + args + " >" +
                                (dir / "out.txt").string() + " 2>" + (dir / "err.txt").string();
    const int status = std::system(command.c_str());
    *out = ReadAll(dir / "out.txt");
    *err = ReadAll(dir / "err.txt");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string out, err;
  const std::string seq = (dir / "seq").string();
  ASSERT_EQ(run("synth-thermal --out " + seq + " --material cardboard --frames 250 --seed 3 " +
                    "--prior-prints 0",
                &out, &err),
            0)
      << err;
  // A camera looking straight down from 200 mm; the surface a box whose top (z = -20 mm,
  // 20 mm toward the camera) covers the whole view.
  SurfaceMapping mapping;
  mapping.thermal.image_size = {160, 120};
  mapping.thermal.camera_matrix = cv::Matx33d(100, 0, 79.5, 0, 100, 59.5, 0, 0, 1);
  mapping.surface_to_thermal = {cv::Matx33d::eye(), {0, 0, 200}};
  mapping.plane_mm = {-1000, -1000, 2000, 2000};
  WriteFileAtomically((dir / "surface.yml").string(), SurfaceMappingYaml(mapping));
  std::ofstream(dir / "box.obj") << "v -500 -500 -20\nv 500 -500 -20\nv 500 500 -20\n"
                                    "v -500 500 -20\nv -500 -500 0\nv 500 -500 0\n"
                                    "f 1 2 3 4\nf 1 2 6 5\n";
  ASSERT_EQ(run("touch --thermal " + seq + " --json --surface " + (dir / "surface.yml").string() +
                    " --surface-mesh " + (dir / "box.obj").string(),
                &out, &err),
            0)
      << err;
  const nlohmann::json touch = nlohmann::json::parse(out.substr(0, out.find('\n')));
  ASSERT_TRUE(touch.contains("surface_mm")) << out;
  // The ray of pixel (x, y) meets the top 180 mm in front of the camera.
  const double x = touch["x"], y = touch["y"];
  EXPECT_NEAR(touch["surface_mm"][0].get<double>(), (x - 79.5) / 100 * 180, 0.02) << out;
  EXPECT_NEAR(touch["surface_mm"][1].get<double>(), (y - 59.5) / 100 * 180, 0.02) << out;
  // A mesh file that is not one: one error line naming it, exit 2.
  std::ofstream(dir / "bad.obj") << "v 0 0 0\nf 1 2 3\n";
  EXPECT_EQ(run("touch --thermal " + seq + " --json --surface " + (dir / "surface.yml").string() +
                    " --surface-mesh " + (dir / "bad.obj").string(),
                &out, &err),
            2);
  EXPECT_EQ(err.rfind("handar: error: ", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("bad.obj"), std::string::npos) << err;
  std::ofstream(dir / "bad.glb") << "not a glb";
  EXPECT_EQ(run("touch --thermal " + seq + " --surface " + (dir / "surface.yml").string() +
                    " --surface-mesh " + (dir / "bad.glb").string(),
                &out, &err),
            2);
  EXPECT_NE(err.find("bad.glb"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace handar
