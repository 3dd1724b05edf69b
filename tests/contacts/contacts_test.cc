// Contact maps: the ray caster against hand-computed hits and brute force, fusion against
// a hand-worked example, warm regions on a synthetic image, and the whole pipeline on
// simulated captures against their printed ground truth.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "app/config.h"
#include "app/contact_pipeline.h"
#include "contacts/contact_mapper.h"
#include "contacts/triangle_mesh.h"
#include "contacts/warm_regions.h"
#include "synth/contact_capture.h"

namespace handar {
namespace {

TEST(TriangleMesh, MollerTrumboreHitsAndMissesOneTriangle) {
  const TriangleMesh mesh({{0, 0, 0}, {10, 0, 0}, {0, 10, 0}}, {{0, 1, 2}});
  RayHit hit;
  ASSERT_TRUE(mesh.Intersect({2, 3, 5}, {0, 0, -1}, &hit));
  EXPECT_NEAR(hit.distance, 5.0, 1e-9);
  EXPECT_NEAR((hit.point - Eigen::Vector3d(2, 3, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((hit.normal - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-9);
  // From below the normal faces the ray's origin.
  ASSERT_TRUE(mesh.Intersect({2, 3, -4}, {0, 0, 1}, &hit));
  EXPECT_NEAR(hit.distance, 4.0, 1e-9);
  EXPECT_NEAR(hit.normal.z(), -1.0, 1e-9);
  // An oblique ray: from (0,0,10) toward (3,3,0).
  const Eigen::Vector3d d = Eigen::Vector3d(3, 3, -10).normalized();
  ASSERT_TRUE(mesh.Intersect({0, 0, 10}, d, &hit));
  EXPECT_NEAR((hit.point - Eigen::Vector3d(3, 3, 0)).norm(), 0.0, 1e-9);
  EXPECT_FALSE(mesh.Intersect({8, 8, 5}, {0, 0, -1}, &hit));  // beyond the hypotenuse
  EXPECT_FALSE(mesh.Intersect({2, 3, 5}, {1, 0, 0}, &hit));   // parallel to the plane
  EXPECT_FALSE(mesh.Intersect({2, 3, 5}, {0, 0, 1}, &hit));   // pointing away
}

TEST(TriangleMesh, HierarchyAgreesWithBruteForceOnTheTeapot) {
  const TriangleMesh mesh = MeshFromGltf(MakeContactTeapot());
  ASSERT_GT(mesh.triangles().size(), 4000u);
  // Brute force: every triangle as a mesh of its own.
  std::vector<TriangleMesh> singles;
  for (const Eigen::Vector3i& t : mesh.triangles())
    singles.emplace_back(std::vector<Eigen::Vector3f>{mesh.vertices()[t[0]], mesh.vertices()[t[1]],
                                                      mesh.vertices()[t[2]]},
                         std::vector<Eigen::Vector3i>{{0, 1, 2}});
  cv::RNG rng(5);
  int hits = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d origin(rng.uniform(-200.0, 200.0), rng.uniform(-50.0, 200.0),
                                 rng.uniform(-200.0, 200.0));
    const Eigen::Vector3d target(rng.uniform(-60.0, 60.0), rng.uniform(0.0, 100.0),
                                 rng.uniform(-40.0, 40.0));
    const Eigen::Vector3d d = (target - origin).normalized();
    double best = std::numeric_limits<double>::infinity();
    for (const TriangleMesh& one : singles) {
      RayHit h;
      if (one.Intersect(origin, d, &h)) best = std::min(best, h.distance);
    }
    RayHit hit;
    const bool found = mesh.Intersect(origin, d, &hit);
    ASSERT_EQ(found, std::isfinite(best)) << i;
    if (found) {
      ++hits;
      EXPECT_NEAR(hit.distance, best, 1e-6) << i;
    }
  }
  EXPECT_GT(hits, 100);
}

ContactCandidate Candidate(int camera, Eigen::Vector3d p, double angle) {
  ContactCandidate c;
  c.camera = camera;
  c.position_mm = p;
  c.axis_angle_deg = angle;
  c.radius_mm = 5;
  return c;
}

TEST(ContactMapper, FusionKeepsTheViewNearestTheNormalWithin9mm) {
  const TriangleMesh mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
  const ContactMapper mapper(ContactParams(), &mesh);
  const std::vector<Contact> contacts = mapper.Fuse(
      {Candidate(0, {0, 0, 0}, 30), Candidate(1, {5, 0, 0}, 10), Candidate(2, {30, 0, 0}, 20),
       Candidate(3, {9.5, 0, 0}, 5), Candidate(2, {0, 8.5, 0}, 40)});
  // 3 (9.5,0,0) at 5 deg first; 1 (5,0,0) joins it (4.5 mm); 2 (30,0,0) alone; 0 (0,0,0) is
  // 9.5 mm from the first kept point, so starts its own; (0,8.5,0) joins 0.
  ASSERT_EQ(contacts.size(), 3u);
  EXPECT_EQ(contacts[0].best.camera, 3);
  EXPECT_EQ(contacts[0].cameras, (std::vector<int>{3, 1}));
  EXPECT_EQ(contacts[1].best.camera, 2);
  EXPECT_EQ(contacts[2].best.camera, 0);
  EXPECT_EQ(contacts[2].cameras, (std::vector<int>{0, 2}));
}

TEST(WarmRegions, FindsEveryPrintWithItsCentreAgainstTheObjectTemperature) {
  cv::Mat celsius(120, 160, CV_32F, cv::Scalar(20.0));  // background
  cv::Mat mask = cv::Mat::zeros(celsius.size(), CV_8U);
  cv::circle(mask, {80, 60}, 55, 255, -1);
  celsius.setTo(24.0, mask);  // the object, warmer than the room
  const std::vector<cv::Point2d> centres = {{60.3, 40.6}, {100.7, 55.2}, {75.5, 90.4}};
  for (int y = 0; y < celsius.rows; ++y)
    for (int x = 0; x < celsius.cols; ++x) {
      if (!mask.at<uint8_t>(y, x)) continue;
      for (const cv::Point2d& c : centres) {
        const double r2 = (x - c.x) * (x - c.x) + (y - c.y) * (y - c.y);
        celsius.at<float>(y, x) += static_cast<float>(2.0 * std::exp(-r2 / (2 * 3.0 * 3.0)));
      }
    }
  WarmRegionDetector detector{WarmRegionParams()};
  std::vector<WarmRegion> regions;
  double object_c = 0;
  detector.Process(celsius, mask, &regions, &object_c);
  EXPECT_NEAR(object_c, 24.0, 0.05);
  ASSERT_EQ(regions.size(), 3u);
  for (const cv::Point2d& c : centres) {
    double nearest = 1e9;
    for (const WarmRegion& r : regions)
      nearest = std::min(nearest, cv::norm(r.center - cv::Point2d(c)));
    EXPECT_LT(nearest, 0.3) << c;
  }
  // A Gaussian of sigma 3 is at half its peak at 1.18 sigma (3x3 mean widens it a little).
  for (const WarmRegion& r : regions) EXPECT_NEAR(r.radius_px, 3.5, 0.6);
}

std::vector<ContactView> ViewsOf(const ContactCapture& capture) {
  std::vector<ContactView> views;
  for (size_t k = 0; k < capture.cameras.size(); ++k) {
    cv::Mat celsius;
    capture.frames[k][0].convertTo(celsius, CV_32F, 0.01, -273.15);
    views.push_back({"cam" + std::to_string(k), capture.cameras[k], celsius});
  }
  return views;
}

// The eval's small version: a few captures of the teapot, every print placed where some
// camera sees it, 8-bit frames with noise.
TEST(ContactPipeline, SimulatedCapturesMeetPrecisionRecallAndError) {
  const Config config;
  const GltfModel teapot = MakeContactTeapot();
  ContactPipeline pipeline(teapot, config.contact_regions, config.contacts);
  ContactScore total;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    ContactCaptureSpec spec;
    spec.seed = seed;
    spec.material = seed % 2 ? "ceramic" : "pvc";
    spec.min_prints = 3;
    spec.max_prints = 6;
    const ContactCapture capture = SimulateContactCapture(spec, &teapot);
    ASSERT_GE(capture.prints.size(), 3u);
    const ContactMapResult result = pipeline.Run(ViewsOf(capture));
    const ContactScore s = ScoreContacts(capture.prints, result.contacts, config.contacts.merge_mm);
    total.Add(s);
  }
  EXPECT_GE(total.Precision(), 0.95);
  EXPECT_GE(total.Recall(), 0.95);
  EXPECT_LE(total.MedianErrorMm(), 3.0);
}

TEST(ContactPipeline, CameraThatSeesNothingIsAnInputError) {
  const Config config;
  const GltfModel teapot = MakeContactTeapot();
  ContactPipeline pipeline(teapot, config.contact_regions, config.contacts);
  ContactCaptureSpec spec;
  spec.cameras = 1;
  spec.min_prints = spec.max_prints = 1;
  ContactCapture capture = SimulateContactCapture(spec, &teapot);
  std::vector<ContactView> views = ViewsOf(capture);
  views[0].camera.tvec = cv::Vec3d(0, 0, -500);  // the object behind the camera
  try {
    pipeline.Run(views);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find("sees nothing of the object"), std::string::npos);
  }
}

}  // namespace
}  // namespace handar
