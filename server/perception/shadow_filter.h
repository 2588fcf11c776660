#pragma once

#include "base/laser_scan.h"
#include "legd/v1/perception.pb.h"

namespace legd::perception {

// Removes veiling returns ("shadow points"): where two neighbouring beams
// hit surfaces at very different ranges, the line between their points runs
// almost along the beam, and the farther point is the background seen past an
// edge (or a mixed pixel straddling it), not a surface facing the sensor.
// ROS laser pipelines remove these before anything else (laser_filters'
// ScanShadowsFilter). In leg_tracker's training scans 69-88 % of the
// labelled legs' end beams have no return beside them (docs/algorithm.md
// §1; why is not recorded), so the classifiers learnt "no return beside me"
// as part of a leg. A raw R2000 scan, or the simulation, keeps the
// background beside the leg; the filter makes such scans look more like the
// training ones.
//
// Every consecutive pair of valid beams (i, i + 1) whose segment makes an
// angle below min_angle_deg with the nearer point's beam marks the farther
// point; marked beams and `neighbors` further beams beyond each (away from
// the edge) become NaN. Decided on the input ranges, so a chain of mixed
// pixels goes too. Returns the number of beams removed.
int RemoveShadowPoints(const v1::ShadowFilterConfig& config, LaserScan* scan);

}  // namespace legd::perception
