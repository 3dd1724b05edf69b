// `handar eval-occlusion` over scenes where the right hand sweeps in front of the left:
// with the exact masks and pose the hands hide what lies under them and nothing else;
// bad input is one error line and writes nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/paths.h"
#include "support/cli_test.h"

namespace handar {
namespace {

namespace fs = std::filesystem;
using test::Slurp;

class OcclusionCli : public test::CliTest {};

TEST_F(OcclusionCli, TheExactHandsHideWhatLiesUnderThem) {
  // 60 frames: half of the right hand's sweep, which crosses the left hand once.
  ASSERT_EQ(Run("eval-occlusion --background " + DataPath("assets/backgrounds/board.jpg") +
                " --seeds 3 --frames 60 --out " + Path("eval")),
            0)
      << err_;
  const nlohmann::json summary = nlohmann::json::parse(Slurp(dir_ / "eval" / "summary.json"));
  EXPECT_EQ(summary["runs"], 1);
  const nlohmann::json& exact = summary["exact"];
  EXPECT_EQ(exact["frames"], 60);
  EXPECT_GT(exact["by_hand"]["right"]["under"].get<int>(), 1000);
  EXPECT_GE(exact["hidden_under_hand_pct"].get<double>(), 90);
  EXPECT_LE(exact["hidden_visible_pct"].get<double>(), 1);
  // The bundled hand's palm skin stands about 22 mm above its frame's origin.
  EXPECT_NEAR(summary["palm_skin_in_front_of_origin_mm"].get<double>(), 22, 4);
  EXPECT_EQ(Slurp(dir_ / "eval" / "table.md"), out_);
}

TEST_F(OcclusionCli, BadInputIsOneErrorLineAndWritesNothing) {
  fs::create_directories(dir_ / "empty");
  ExpectInputError("eval-occlusion --frames 0 --out " + Path("out"), "--frames");
  ExpectInputError("eval-occlusion --seeds 9-3 --out " + Path("out"), "--seeds");
  ExpectInputError("eval-occlusion --background " + Path("empty") + " --out " + Path("out"),
                   "no image files");
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

}  // namespace
}  // namespace handar
