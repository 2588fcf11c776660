#pragma once

#include "absl/status/statusor.h"
#include "drivers/bag/annotated_bag.h"
#include "sim/sim_uri.h"

namespace legd::eval {

// Runs a scenario in simulated time for uri.duration_s and returns it as an
// annotated dataset, exactly like a benchmark bag: scans, the robot's
// (perfect) odometry pose and the ground truth in the sensor frame.
bag::AnnotatedDataset SimulateDataset(const sim::SimUri& uri);

}  // namespace legd::eval
