// glTF loading: the bundled assets, a write/read round trip of the generated models,
// and clear InputErrors (naming the file) for missing, truncated, corrupt or
// inconsistent files and missing textures; unsupported features listed once by name.
#include "render/gltf_model.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "core/errors.h"
#include "core/paths.h"
#include "render/gltf_writer.h"
#include "render/model_pose.h"
#include "synth/teapot.h"
#include "synth/test_models.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

std::string TempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "handar_render_tests";
  fs::create_directories(dir);
  return (dir / name).string();
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Expects LoadGltf(path) to throw an InputError whose message has `path` and `needle`.
void ExpectLoadError(const std::string& path, const std::string& needle) {
  try {
    LoadGltf(path);
    ADD_FAILURE() << path << " loaded";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// A minimal .gltf: one triangle in a base64 buffer, then `extra` JSON members.
std::string TriangleGltf(const std::string& extra) {
  // Three float vec3 positions (0,0,0), (1,0,0), (0,1,0): 36 bytes.
  const std::string buffer =
      "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
    "nodes":[{"mesh":0}],
    "meshes":[{"primitives":[{"attributes":{"POSITION":0}MATERIAL}]}],
    "buffers":[{"byteLength":36,"uri":")" +
         buffer + R"("}],
    "bufferViews":[{"buffer":0,"byteLength":36}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",
                  "min":[0,0,0],"max":[1,1,0]}])" +
         extra + "}";
}

std::string WithMaterial(std::string gltf, const std::string& material) {
  return gltf.replace(gltf.find("MATERIAL"), 8, material);
}

TEST(GltfModel, LoadsTheBundledTeapot) {
  const GltfModel model = LoadGltf(DataPath("assets/models/teapot.glb"));
  ASSERT_EQ(model.meshes.size(), 1u);
  const GltfPrimitive& p = model.meshes[0].primitives[0];
  const GltfPrimitive expected = TessellateTeapot(8, 1.0 / 30);
  EXPECT_EQ(p.positions.size(), expected.positions.size());
  EXPECT_EQ(p.indices, expected.indices);
  EXPECT_NEAR(p.max.y - p.min.y, 3.15 / 30, 1e-4);  // the teapot's height, lid knob included
  ASSERT_EQ(model.textures.size(), 3u);
  EXPECT_EQ(model.textures[0].rgba.size(), cv::Size(256, 256));
  EXPECT_EQ(model.textures[0].min_filter, 9985);  // LINEAR_MIPMAP_NEAREST
  EXPECT_GE(model.materials[0].normal.texture, 0);
  EXPECT_TRUE(model.unsupported.empty());
}

TEST(GltfModel, LoadsTheRiggedHands) {
  for (const char* file :
       {"assets/models/generic-hand-left.glb", "assets/models/generic-hand-right.glb"}) {
    const GltfModel model = LoadGltf(DataPath(file));
    ASSERT_EQ(model.skins.size(), 1u) << file;
    EXPECT_EQ(model.skins[0].joints.size(), 25u);
    EXPECT_GE(model.FindNode("index-finger-tip"), 0);
    const GltfPrimitive& p = model.meshes[0].primitives[0];
    EXPECT_EQ(p.joints.size(), p.positions.size());
    EXPECT_EQ(p.weights.size(), p.positions.size());
  }
}

TEST(GltfModel, GeneratedModelsSurviveAWriteReadRoundTrip) {
  const GltfModel panels = MakePanelsModel();
  const std::string path = TempPath("panels.glb");
  SaveGlb(panels, path);
  const GltfModel loaded = LoadGltf(path);
  ASSERT_EQ(loaded.materials.size(), panels.materials.size());
  for (size_t i = 0; i < panels.materials.size(); ++i) {
    EXPECT_EQ(loaded.materials[i].alpha_mode, panels.materials[i].alpha_mode) << i;
    EXPECT_EQ(loaded.materials[i].double_sided, panels.materials[i].double_sided) << i;
    EXPECT_EQ(loaded.materials[i].base_color_factor, panels.materials[i].base_color_factor) << i;
  }
  ASSERT_EQ(loaded.nodes.size(), panels.nodes.size());
  EXPECT_EQ(loaded.meshes[0].primitives[0].colors, panels.meshes[0].primitives[0].colors);
  EXPECT_EQ(cv::norm(loaded.textures[0].rgba, panels.textures[0].rgba, cv::NORM_INF), 0);
  EXPECT_FLOAT_EQ(loaded.nodes[4].rotation.y, panels.nodes[4].rotation.y);
}

TEST(GltfModel, MissingFileIsAnInputError) {
  ExpectLoadError(TempPath("does-not-exist.glb"), "cannot read");
  // Found by fuzzing a surface file's `mesh: /`: tinygltf took a directory's size as ~2^63
  // bytes and threw std::bad_alloc.
  const std::string dir = TempPath("a-folder.glb");
  std::filesystem::create_directories(dir);
  ExpectLoadError(dir, "not a regular file");
  // Found by libFuzzer (a surface file's `mesh:`): a name longer than the system allows threw
  // std::filesystem::filesystem_error from the file-type check.
  ExpectLoadError(TempPath(std::string(5000, 'm') + ".glb"), "cannot read");
}

TEST(GltfModel, CorruptGlbIsAnInputError) {
  const std::string glb = ReadFile(DataPath("assets/models/teapot.glb"));
  ASSERT_GT(glb.size(), 2000u);
  const std::string truncated = TempPath("truncated.glb");
  WriteFile(truncated, glb.substr(0, 2000));
  ExpectLoadError(truncated, "not a valid glTF binary");
  std::string scrambled = glb;
  for (size_t i = 20; i < 400; ++i) scrambled[i] = static_cast<char>(i * 37);
  const std::string corrupt = TempPath("corrupt.glb");
  WriteFile(corrupt, scrambled);
  ExpectLoadError(corrupt, "not a valid glTF");
  const std::string empty = TempPath("empty.glb");
  WriteFile(empty, "");
  ExpectLoadError(empty, "not a valid glTF");
}

TEST(GltfModel, DamagedFilesLoadOrFailCleanly) {
  // Bytes flipped at random (JSON chunk, binary chunk, headers): every variant either
  // loads or is an InputError; none crashes.
  const std::string glb = ReadFile(DataPath("assets/models/panels.glb"));
  std::mt19937 rng(11);
  int failed = 0;
  for (int trial = 0; trial < 150; ++trial) {
    std::string damaged = glb;
    const int flips = 1 + trial % 4;
    for (int k = 0; k < flips; ++k) {
      const size_t at =
          trial % 2 ? rng() % std::min<size_t>(damaged.size(), 2000) : rng() % damaged.size();
      damaged[at] = static_cast<char>(rng());
    }
    const std::string path = TempPath("damaged.glb");
    WriteFile(path, damaged);
    try {
      LoadGltf(path);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput) << e.what();
      ++failed;
    }
  }
  EXPECT_GT(failed, 10);
}

TEST(GltfModel, AccessorPastItsBufferIsAnInputError) {
  std::string gltf = WithMaterial(TriangleGltf(""), "");
  gltf.replace(gltf.find("\"count\":3"), 9, "\"count\":9");
  const std::string path = TempPath("overrun.gltf");
  WriteFile(path, gltf);
  ExpectLoadError(path, "POSITION");
}

// Found by fuzzing: tinygltf accepts INT (5124) and DOUBLE (5130) components, which glTF
// does not allow; they were read as 4-byte floats, and a signed-int index converted to an
// out-of-range uint32 (undefined behaviour). Both are refused by name now.
TEST(GltfModel, ComponentTypesOutsideGltfAreInputErrors) {
  for (const char* type : {"5124", "5130"}) {
    std::string gltf = WithMaterial(TriangleGltf(""), ",\"indices\":1");
    gltf.replace(
        gltf.find("\"min\":[0,0,0],\"max\":[1,1,0]}"), 28,
        std::string("\"min\":[0,0,0],\"max\":[1,1,0]},{\"bufferView\":0,\"componentType\":") +
            type + ",\"count\":3,\"type\":\"SCALAR\"}");
    const std::string path = TempPath(std::string("component_") + type + ".gltf");
    WriteFile(path, gltf);
    ExpectLoadError(path, "unknown component type");
  }
}

// Counts and offsets from the file could wrap around: a count of 2^62 VEC3 floats asked the
// reader for 3 x 2^62 floats and spans 12 x 2^62 bytes, 0 modulo 2^64, so the bounds check
// passed. They are checked before any sum or product is formed now (tinygltf refuses a huge
// byteStride itself).
TEST(GltfModel, HugeCountsAndOffsetsAreInputErrors) {
  const struct {
    const char* from;
    const char* to;
    const char* problem;
  } cases[] = {
      {"\"count\":3", "\"count\":4611686018427387904", "more than its data holds"},
      {"\"bufferView\":0,", "\"bufferView\":0,\"byteOffset\":18446744073709551612,",
       "past the end"},
      {"\"byteLength\":36}]", "\"byteLength\":36,\"byteStride\":9223372036854775808}]",
       "byteStride"},
  };
  for (const auto& c : cases) {
    std::string gltf = WithMaterial(TriangleGltf(""), "");
    gltf.replace(gltf.find(c.from), std::string(c.from).size(), c.to);
    const std::string path = TempPath("huge.gltf");
    WriteFile(path, gltf);
    ExpectLoadError(path, c.problem);
  }
}

// Found by libFuzzer with AddressSanitizer: tinygltf hands an image in a buffer view to the
// image decoder without checking that the view lies inside its buffer, and the decoder read
// past the buffer's end. LoadGltf's decoder checks the view first.
TEST(GltfModel, ImageBufferViewPastItsBufferIsAnInputError) {
  std::string gltf =
      WithMaterial(TriangleGltf(R"(,"images":[{"bufferView":1,"mimeType":"image/png"}])"), "");
  gltf.replace(gltf.find("\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}]"), 44,
               "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36},"
               "{\"buffer\":0,\"byteOffset\":20,\"byteLength\":4000}]");
  const std::string path = TempPath("image_view_past_buffer.gltf");
  WriteFile(path, gltf);
  ExpectLoadError(path, "");
}

TEST(GltfModel, MissingTextureFileIsAnInputErrorNamingIt) {
  const std::string path = TempPath("missing-texture.gltf");
  WriteFile(path, WithMaterial(TriangleGltf(R"(,
    "materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],
    "textures":[{"source":0}],"images":[{"uri":"no-such-texture.png"}])"),
                               ",\"material\":0"));
  ExpectLoadError(path, "no-such-texture.png");
}

TEST(GltfModel, AnimationsAreReadAndSampled) {
  // Node 0 moves from (0, 0, 0) to (0, 4, 0) in 2 s; a weights channel is listed as
  // unsupported (no morph targets).
  const std::string path = TempPath("animated.gltf");
  // The triangle's 9 floats, the key times {0, 2} and the translations.
  const std::string buffer =
      "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"
      "AAAAAAAAAEAAAAAAAAAAAAAAAAAAAAAAAACAQAAAAAA=";
  WriteFile(path, R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
    "nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
    "buffers":[{"byteLength":68,"uri":")" +
                      buffer + R"("}],
    "bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":8},
                   {"buffer":0,"byteOffset":44,"byteLength":24}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",
                  "min":[0,0,0],"max":[1,1,0]},
                 {"bufferView":1,"componentType":5126,"count":2,"type":"SCALAR",
                  "min":[0],"max":[2]},
                 {"bufferView":2,"componentType":5126,"count":2,"type":"VEC3"}],
    "animations":[{"name":"rise","samplers":[{"input":1,"output":2,"interpolation":"LINEAR"}],
                   "channels":[{"sampler":0,"target":{"node":0,"path":"translation"}},
                               {"sampler":0,"target":{"node":0,"path":"weights"}}]}]})");
  const GltfModel model = LoadGltf(path);
  ASSERT_EQ(model.animations.size(), 1u);
  EXPECT_EQ(model.animations[0].name, "rise");
  EXPECT_FLOAT_EQ(model.animations[0].duration, 2.0f);
  ModelPose pose(model);
  pose.Animate(0, 1.5);
  EXPECT_NEAR(pose.NodeTransform(0)[3].y, 3.0, 1e-5);
  EXPECT_EQ(model.unsupported, std::vector<std::string>{"morph target weight animation"});
}

TEST(GltfModel, UnsupportedFeaturesAreListedOnceByName) {
  const std::string path = TempPath("extensions.gltf");
  WriteFile(path, WithMaterial(TriangleGltf(R"(,
    "extensionsUsed":["KHR_materials_clearcoat"],
    "cameras":[{"type":"perspective","perspective":{"yfov":1,"znear":0.1}}],
    "materials":[{"extensions":{"KHR_materials_clearcoat":{}}},
                 {"extensions":{"KHR_materials_clearcoat":{}}}])"),
                               ",\"material\":0"));
  const GltfModel model = LoadGltf(path);
  EXPECT_EQ(model.meshes[0].primitives[0].positions.size(), 3u);
  EXPECT_EQ(model.meshes[0].primitives[0].normals.size(), 3u);  // computed: flat triangle
  EXPECT_NEAR(model.meshes[0].primitives[0].normals[0].z, 1.0, 1e-6);
  const std::vector<std::string> expected = {"extension KHR_materials_clearcoat",
                                             "cameras (the calibrated camera is used)",
                                             "material extension KHR_materials_clearcoat"};
  EXPECT_EQ(model.unsupported, expected);
}

}  // namespace
}  // namespace handar
