#pragma once

#include <vector>

#include "base/laser_scan.h"
#include "legd/v1/perception.pb.h"
#include "server/perception/point_cluster.h"

namespace legd::perception {

// Splits a scan into clusters of valid points (see SegmentationMethod in
// perception.proto), keeps those with min_points..max_points points whose mean
// lies within max_detection_distance_m, and returns them ordered by first beam.
std::vector<PointCluster> SegmentScan(const LaserScan& scan, const v1::SegmentationConfig& config);

// The two methods on already-extracted points (beam order), without filtering.
// The points must be ValidPoints of a scan with that increment (Euclidean
// prunes by each point's range and beam angle).
std::vector<PointCluster> EuclideanClusters(const std::vector<ScanPoint>& points,
                                            double angle_increment_rad, double distance_m);
std::vector<PointCluster> JumpDistanceClusters(const std::vector<ScanPoint>& points,
                                               double distance_m);

}  // namespace legd::perception
