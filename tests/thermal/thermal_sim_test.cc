// The thermal simulator: the heat model against hand-computed answers (the contact
// temperature of two semi-infinite bodies, which the material's effusivity sets; the
// ordering of materials the paper reports), and the scene renderer: seeded and
// byte-reproducible, ground truth where the print is, 8-bit discretisation.
#include <gtest/gtest.h>

#include <cmath>

#include "io/thermal_sequence.h"
#include "synth/thermal_protocol.h"
#include "synth/thermal_scene.h"
#include "synth/thermal_surface.h"

namespace handar {
namespace {

// Contact of a finger at 35 with a thick block at 25 through a near-perfect contact:
// the interface settles at (e_skin 35 + e_block 25) / (e_skin + e_block).
TEST(ThermalSurface, ContactTemperatureFollowsTheEffusivities) {
  for (const ThermalSolid& block : {ThermalSolid{0.19, 1.4e6}, ThermalSolid{1.0, 2.1e6}}) {
    ThermalMaterial m;
    m.name = "block";
    m.solid = block;
    m.thickness_mm = 30;
    m.contact_conductance = 2e5;
    ThermalSurface surface(m, {41, 41}, 1.0, 25.0);
    const double e_skin = kSkin.Effusivity(), e_block = block.Effusivity();
    const double expected = (e_skin * 35 + e_block * 25) / (e_skin + e_block);
    // The finger's own resistance sqrt(pi t)/e, as the simulator models it.
    const double dt = 0.002;
    for (double t = dt / 2; t < 1.0; t += dt) {
      const double h = 1.0 / (1.0 / m.contact_conductance + std::sqrt(M_PI * t) / e_skin);
      surface.Advance(dt, {{{20.5, 20.5}, 15, 1, h, 35}});
    }
    EXPECT_NEAR(surface.TopTemperature({20.5, 20.5}), expected, 0.08 * (expected - 25))
        << "effusivity " << e_block;
  }
}

TEST(ThermalSurface, HeatSpreadsAndFadesWithoutCreatingEnergy) {
  const ThermalMaterial& paper = ThermalMaterialByName("paper");
  ThermalSurface surface(paper, {60, 60}, 1.0, 20.0);
  for (int i = 0; i < 50; ++i) surface.Advance(0.01, {{{30, 30}, 5, 1, 1500, 33}});
  double stored = surface.StoredHeat(), centre = surface.TopTemperature({30, 30});
  EXPECT_GT(centre, 24);
  EXPECT_NEAR(surface.TopTemperature({50, 50}), 20, 1e-6);  // far away: untouched
  for (int i = 0; i < 20; ++i) {
    surface.Advance(0.1, {});
    const double now = surface.StoredHeat(), c = surface.TopTemperature({30, 30});
    EXPECT_LE(now, stored * (1 + 1e-6));  // only losses to the air and the depth
    EXPECT_LT(c, centre);
    EXPECT_GT(c, 20);
    stored = now, centre = c;
  }
}

double PrintContrastAfter(const std::string& material, double after_release) {
  const ThermalMaterial& m = ThermalMaterialByName(material);
  ThermalSurface surface(m, {40, 40}, 1.0, 25.0);
  const double e_skin = kSkin.Effusivity();
  for (double t = 0.0025; t < 0.5; t += 0.005)
    surface.Advance(
        0.005,
        {{{20, 20}, 5, 1, 1.0 / (1.0 / m.contact_conductance + std::sqrt(M_PI * t) / e_skin), 33}});
  surface.Advance(after_release, {});
  return m.emissivity * (surface.TopTemperature({20, 20}) - 25);  // as the camera sees it
}

// Paper 5.2.1: the print is clear on paper, weaker on glass and ceramic, gone on steel.
TEST(ThermalSurface, MaterialsOrderAsThePaperReports) {
  const double paper = PrintContrastAfter("paper", 0.3);
  const double glass = PrintContrastAfter("glass", 0.3);
  const double steel = PrintContrastAfter("steel", 0.3);
  EXPECT_GT(paper, glass);
  EXPECT_GT(glass, 0.5);
  EXPECT_LT(steel, 0.1);  // below what an 8-bit 25-degree span can show
}

ThermalSceneSpec SmallSpec() {
  ThermalSceneSpec spec = ProtocolSequence(SimulatedUsers()[0], "paper", ProtocolAction::kTouch, 5);
  spec.frames = 250;
  spec.prior_prints.clear();
  return spec;
}

TEST(ThermalScene, SameSeedSameBytesOtherSeedOtherNoise) {
  const auto render = [](ThermalSceneSpec spec) {
    ThermalSceneSimulator sim(spec);
    std::vector<cv::Mat> frames;
    cv::Mat f;
    double t;
    while (sim.Next(&f, &t)) frames.push_back(f.clone());
    return frames;
  };
  ThermalSceneSpec spec = SmallSpec();
  spec.frames = 12;
  const auto a = render(spec), b = render(spec);
  spec.seed += 1;
  const auto c = render(spec);
  ASSERT_EQ(a.size(), 12u);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(cv::norm(a[i], b[i], cv::NORM_INF), 0) << i;
  EXPECT_GT(cv::norm(a[5], c[5], cv::NORM_INF), 0);
}

TEST(ThermalScene, GroundTruthMarksTheFingerThenTheWarmPrint) {
  ThermalSceneSpec spec = SmallSpec();
  spec.quantize_8bit = false;
  ThermalSceneSimulator sim(spec);
  ASSERT_EQ(sim.touches().size(), 1u);
  const TouchTruth truth = sim.touches()[0];
  EXPECT_LT(truth.contact_start, truth.release);
  const cv::Point at(cvRound(truth.px.x), cvRound(truth.px.y));
  ASSERT_TRUE(cv::Rect(10, 10, 140, 100).contains(at));
  cv::Mat f;
  double t;
  double during = 0, after = 0, before = 0, around_after = 0;
  while (sim.Next(&f, &t)) {
    const double c = CentikelvinToCelsius(f.at<uint16_t>(at));
    if (t < 0.1) before = c;
    if (std::abs(t - (truth.contact_start + truth.release) / 2) < 0.006) during = c;
    if (std::abs(t - (truth.release + 0.4)) < 0.006) {
      after = c;
      around_after = CentikelvinToCelsius(f.at<uint16_t>(at.y, at.x + 12));
    }
  }
  EXPECT_NEAR(before, spec.ambient_c, 0.3);
  EXPECT_NEAR(during, spec.hand.finger_c, 1.0);  // the finger hides the contact
  EXPECT_GT(after - around_after, 1.0);          // the print
  EXPECT_LT(after, during);
}

TEST(ThermalScene, EightBitFramesLieOnA25DegreeGrid) {
  ThermalSceneSpec spec = SmallSpec();
  spec.frames = 3;
  ThermalSceneSimulator sim(spec);
  cv::Mat f;
  double t;
  ASSERT_TRUE(sim.Next(&f, &t));
  const double low = spec.ambient_c - 5, step = 25.0 / 255;
  for (int y = 0; y < f.rows; y += 7)
    for (int x = 0; x < f.cols; x += 7) {
      const double level = (CentikelvinToCelsius(f.at<uint16_t>(y, x)) - low) / step;
      EXPECT_NEAR(level, std::round(level), 0.06) << x << "," << y;
    }
}

}  // namespace
}  // namespace handar
