#pragma once

#include <array>
#include <string>
#include <vector>

#include "base/laser_scan.h"
#include "server/perception/point_cluster.h"

namespace legd::perception {

// Geometric features of one cluster. Every value is finite for every cluster
// (1 and 2 points, collinear or coincident points included): where a feature
// is undefined its documented fallback is used (docs/algorithm.md).
struct ClusterFeatures {
  // The paper's features (Eq. 3).
  double girth_m = 0;  // G: sum of distances between consecutive points
  double width_m = 0;  // W: distance from first to last point

  // The Arras / leg_tracker set (leg-detection.md §1.3, leg_tracker order).
  double num_points = 0;
  double std_m = 0;                  // sqrt(sum |p - mean|^2 / (n - 1))
  double avg_median_dev_m = 0;       // sum |p - median| / n
  double occluded_right = 1;         // 0 when the beam before the first point is valid and farther
  double occluded_left = 1;          // 0 when the beam after the last point is valid and farther
  double linearity_m2 = 0;           // sum of squared residuals to the best line
  double circularity_m2 = 0;         // sum of squared residuals to the LS circle
  double radius_m = 0;               // LS circle radius (leg_tracker leaves it 0; we fit it)
  double boundary_length_m = 0;      // = girth
  double boundary_regularity_m = 0;  // std of consecutive distances (leg_tracker's formula)
  double mean_curvature = 0;         // 1/m
  double mean_angular_difference_rad = 0;
  double iav_rad = 0;  // inscribed angle mean
  double iav_std_rad = 0;
  double median_x_m = 0;  // component-wise median of the points
  double median_y_m = 0;
  double distance_m = 0;  // |median|
  double distance_per_point_m = 0;

  // Ours: point spacing relative to what the scanner gives at that range on a
  // surface facing it (mean consecutive distance / (distance * |dtheta|)).
  // Resolution- and range-independent; legs (round, small) and flat clutter differ.
  double mean_spacing_m = 0;
  double spacing_ratio = 0;

  // Shape as a laser of any resolution sees it (shape_features.h): on the
  // cluster averaged down to about 2 cm between points.
  double shape_points = 0;         // how many averaged points
  double shape_girth_m = 0;        // their polyline's length
  double shape_std_m = 0;          // RMS distance to their mean
  double shape_linearity_m = 0;    // RMS distance to their best line
  double shape_circularity_m = 0;  // RMS distance to their LS circle (0 below 3 points)
  double shape_radius_m = 1;       // that circle's radius, at most 1 m (1: none, or a straight run)
  double shape_iav_rad = 3.141592653589793;  // mean inscribed angle (pi: a straight run)
  double shape_iav_std_rad = 0;
  double shape_bulge = 0;  // largest distance from the chord over the chord's length
  double shape_spacing_ratio =
      0;  // mean spacing over the scanner's at that range, per averaged point
};

// Computes the features of `cluster`, taken from `scan` (needed for the
// occlusion flags and the beam spacing).
ClusterFeatures ComputeFeatures(const PointCluster& cluster, const LaserScan& scan);

// The outline only: number of points, girth (= boundary length) and width;
// the rest stay 0. What a cluster too wide to be a leg is reported with.
ClusterFeatures ComputeOutlineFeatures(const PointCluster& cluster);

// Only the cheap ones: girth, width, number of points, boundary length,
// median, distance (|median|), distance per point and mean spacing; the rest
// stay 0.
ClusterFeatures ComputeBasicFeatures(const PointCluster& cluster, const LaserScan& scan);

// Adds the basic ones to `features`, which must be ComputeOutlineFeatures of
// the same cluster (so a gate on the outline computes it once).
void AddBasicFeatures(const PointCluster& cluster, const LaserScan& scan,
                      ClusterFeatures* features);

// Adds the rest to `features`, which must be ComputeBasicFeatures of the same
// cluster and scan (so a gated pipeline computes the cheap part once): the
// rich ones and the shape ones (shape_features.h).
void CompleteFeatures(const PointCluster& cluster, const LaserScan& scan,
                      ClusterFeatures* features);

// The two parts of CompleteFeatures, for a classifier that reads only one:
// the occlusion flags and the Arras / leg_tracker set (FeatureSet::kRich),
// and the occlusion flags alone (FeatureSet::kShape adds them to the shape
// features).
void AddRichFeatures(const PointCluster& cluster, const LaserScan& scan, ClusterFeatures* features);
void AddOcclusionFeatures(const PointCluster& cluster, const LaserScan& scan,
                          ClusterFeatures* features);

// Named feature vectors, the inputs of the kernel classifiers.
enum class FeatureSet {
  kPaper,  // (G, W)
  kRich,   // 17 Arras/leg_tracker features minus the two range ones, plus girth and spacing
  kShape,  // 13 that do not depend on the laser's resolution or the range (shape_features.h)
};

std::vector<double> FeatureVector(const ClusterFeatures& f, FeatureSet set);
std::vector<std::string> FeatureNames(FeatureSet set);

}  // namespace legd::perception
