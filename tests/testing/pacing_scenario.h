#pragma once

namespace legd::testing {

// One person pacing across 2.5 m in front of a robot in a walled room: the
// scene of the fault soak and of legd-motion-load, where the robot turns to
// follow most of the time.
inline constexpr char kPacingScenario[] = R"pb(
  name: "soak"
  description: "one person pacing across in front of the robot"
  target_id: 1
  robot {
    start { x_m: 0 y_m: 0 }
    heading_rad: 0
  }
  lidar { samples_per_scan: 900 scan_frequency_hz: 20 range_noise_m: 0.01 max_range_m: 30 }
  walls {
    from { x_m: -4 y_m: -4 }
    to { x_m: 8 y_m: -4 }
  }
  walls {
    from { x_m: 8 y_m: -4 }
    to { x_m: 8 y_m: 4 }
  }
  walls {
    from { x_m: 8 y_m: 4 }
    to { x_m: -4 y_m: 4 }
  }
  walls {
    from { x_m: -4 y_m: 4 }
    to { x_m: -4 y_m: -4 }
  }
  people {
    id: 1
    speed_mps: 0.6
    path {
      waypoints { x_m: 2.5 y_m: -1.2 }
      waypoints { x_m: 2.5 y_m: 1.2 }
      loop: true
    }
  }
)pb";

}  // namespace legd::testing
