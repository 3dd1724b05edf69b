// A simulated contact capture (002, "Methods"): after a grasp the object stands in the
// middle of four thermal cameras, its surface at the room's temperature except where
// fingers left warm prints. Each print's temperature profile comes from the thermal
// simulator (ThermalSurface: contact through the skin's transient resistance for the
// dwell time, then conduction, sinking and cooling until the capture), laid on the mesh
// by the distance from the print's centre. Each camera sees the object through the
// project's renderer: the depth buffer gives the surface point behind every pixel,
// whose temperature the camera then records with optics blur, fixed-pattern and
// temporal noise and 8-bit discretisation over 25 degrees C (Kurz 000, 3.1).
// Everything random comes from the seed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "contacts/contact_mapper.h"
#include "contacts/triangle_mesh.h"
#include "render/gltf_model.h"

namespace handar {

struct ContactCaptureSpec {
  uint64_t seed = 1;
  std::string material = "ceramic";
  int min_prints = 2, max_prints = 8;
  double min_radius_mm = 4, max_radius_mm = 7;  // finger pad contact discs
  double min_dwell_s = 0.5, max_dwell_s = 3;
  double min_age_s = 1, max_age_s = 6;  // release to capture
  double min_finger_c = 30, max_finger_c = 34;
  double min_separation_mm = 22;  // between print centres (fingers side by side)
  double ambient_c = 24;
  double background_offset_c = -1;  // the room behind the object
  double max_tilt_deg = 20;         // object: any turn about its vertical, tilted up to this
  int cameras = 4;
  cv::Size image_size{320, 256};
  double horizontal_fov_deg = 40;
  double min_distance_mm = 360, max_distance_mm = 440;
  double min_elevation_deg = 15, max_elevation_deg = 40;
  double azimuth_jitter_deg = 10;
  // A print is placed only where some camera sees its centre at most this obliquely.
  double max_view_angle_deg = 60;
  // Calibration and localisation error (002's error sources): the poses handed out
  // differ from the ones rendered by a rotation about a random axis and a shift.
  double pose_error_deg = 0.2, pose_error_mm = 0.5;
  int frames = 1;  // per camera, independent temporal noise
  double noise_c = 0.05, fixed_pattern_c = 0.03, blur_px = 0.5;
  bool quantize_8bit = true;
};

struct ContactPrintTruth {
  Eigen::Vector3d position_mm{0, 0, 0};
  Eigen::Vector3d normal{0, 0, 1};
  double radius_mm = 0, dwell_s = 0, age_s = 0, finger_c = 0;
  double peak_rise_c = 0;    // surface rise at the centre when captured, K
  std::vector<int> seen_by;  // cameras seeing the centre within max_view_angle_deg
};

struct ContactCapture {
  ContactCaptureSpec spec;
  GltfModel model;  // object coordinates, mm
  TriangleMesh mesh;
  std::vector<ContactCamera> cameras;        // as calibrated (with the pose error)
  std::vector<std::vector<cv::Mat>> frames;  // per camera: CV_16UC1 centikelvin
  std::vector<ContactPrintTruth> prints;
};

// The teapot in millimetres (10.5 cm tall, standing on y = 0), one plain double-sided
// material.
GltfModel MakeContactTeapot();

// Simulates a capture of `model` (mm; the teapot when null).
ContactCapture SimulateContactCapture(const ContactCaptureSpec& spec,
                                      const GltfModel* model = nullptr);

// Detected contacts against the prints: pairs nearest first, each used once, within
// `match_mm`; the rest are false positives (contacts) and misses (prints).
struct ContactScore {
  int true_positives = 0, false_positives = 0, false_negatives = 0;
  std::vector<double> errors_mm;  // 3D distance of each matched pair
  void Add(const ContactScore& other);
  double Precision() const;
  double Recall() const;
  double MedianErrorMm() const;
};
ContactScore ScoreContacts(const std::vector<ContactPrintTruth>& prints,
                           const std::vector<Contact>& contacts, double match_mm);

}  // namespace handar
