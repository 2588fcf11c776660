#include "tools/eval/sim_dataset.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "sim/sim_session.h"

namespace legd::eval {

bag::AnnotatedDataset SimulateDataset(const sim::SimUri& uri) {
  bag::AnnotatedDataset ds;
  ds.path =
      absl::StrCat("sim://", uri.scenario_name, "?seed=", uri.seed, "&duration_s=", uri.duration_s);
  ds.scan_topic = "/scan";
  ds.frame_id = "laser";
  ds.has_odometry = true;
  sim::SimSession session(uri.scenario, uri.seed);
  const int scans = static_cast<int>(std::floor(uri.duration_s / session.scan_period_s()));
  for (int i = 0; i < scans; ++i) {
    const sim::SimScan s = session.Next();
    ScanFrame f;
    f.scan = sim::ToLaserScan(s, static_cast<uint64_t>(i), uri.scenario.lidar().max_range_m());
    f.bag_time = f.scan.acquisition_time;
    f.sensor_pose = Rigid2{s.robot.x, s.robot.y, s.robot.yaw};
    f.ground_truth = s.ground_truth;
    f.annotated = true;
    ds.ground_truth_records += static_cast<int>(s.ground_truth.size());
    ds.frames.push_back(std::move(f));
  }
  return ds;
}

}  // namespace legd::eval
