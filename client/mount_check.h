#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "legd/v1/perception_service.pb.h"
#include "nlohmann/json.hpp"

namespace legd::client {

// Checks the LiDAR's mounting pose (robot.sensor_x/y/yaw) against a post
// stood at a place measured on the floor from the base's origin: legd's
// clusters in the base frame put the post where the configured pose says;
// the difference is the pose's error. Fed one LegClusterFrame (FRAME_BASE)
// per scan; for each, the cluster nearest the expected place within the
// search radius counts, and the result is the median over the scans.
class MountCheck {
 public:
  struct Result {
    int scans = 0;  // frames looked at
    int seen = 0;   // of them, with a cluster within the radius
    // The post where legd sees it, base frame, metres (median per axis).
    double seen_x_m = 0;
    double seen_y_m = 0;
    // Seen minus expected: along x (ahead), along y (left), metres; as
    // seen from the base's origin, range (metres) and bearing (radians,
    // counter-clockwise). A yaw error of the mount turns the scan about
    // the LiDAR: from the origin it shows as this bearing error, exactly
    // when the LiDAR sits at the origin, nearly so for a post far from it.
    double error_x_m = 0;
    double error_y_m = 0;
    double range_error_m = 0;
    double bearing_error_rad = 0;
  };

  // INVALID_ARGUMENT naming the flag when `expected` is at the origin
  // (no bearing) or `radius_m` is not > 0.
  static absl::StatusOr<MountCheck> Create(double expected_x_m, double expected_y_m,
                                           double radius_m);

  void Add(const v1::LegClusterFrame& frame);
  // NOT_FOUND when no scan had a cluster within the radius.
  absl::StatusOr<Result> Finish() const;

  // One paragraph for people; the same figures as JSON.
  static std::string Describe(const Result& r, double expected_x_m, double expected_y_m);
  static nlohmann::ordered_json Json(const Result& r, double expected_x_m, double expected_y_m);

 private:
  MountCheck(double x, double y, double radius) : x_(x), y_(y), radius_(radius) {}

  double x_;
  double y_;
  double radius_;
  int scans_ = 0;
  std::vector<double> xs_;
  std::vector<double> ys_;
};

// "X,Y" in metres, as `legctl mount-check X,Y` takes it.
absl::StatusOr<std::pair<double, double>> ParsePlace(const std::string& text);

}  // namespace legd::client
