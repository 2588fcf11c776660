find_package(benchmark CONFIG REQUIRED)

add_library(legd_bench_scenes STATIC synthetic_scan.cc)
target_include_directories(legd_bench_scenes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_bench_scenes PUBLIC legd_perception PRIVATE legd_warnings)

add_executable(legd-bench perception_bench.cc following_bench.cc tracking_bench.cc view_bench.cc bench_models.cc
  bench_main.cc)
target_link_libraries(legd-bench PRIVATE legd_bench_scenes legd_bag legd_model_store legd_core legd_following legd_tracking
  legd_web
  benchmark::benchmark legd_warnings)

# Staleness of streamed frames for a slow client (docs/api.md).
add_executable(legd-stream-staleness stream_staleness.cc)
target_link_libraries(legd-stream-staleness PRIVATE legd_rpc absl::flags absl::flags_parse legd_warnings)

# The motion loop's period and e-stop to zero on the wire with hundreds of
# subscribers (docs/reliability.md): a real legd on the emulators.
add_library(legd_daemon_probe STATIC daemon_probe.cc)
target_include_directories(legd_daemon_probe PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_daemon_probe PUBLIC legd_client legd_testing PRIVATE nlohmann_json::nlohmann_json
  legd_warnings)

add_executable(legd-motion-load motion_under_load.cc)
target_link_libraries(legd-motion-load PRIVATE legd_daemon_probe legd_client legd_roboclaw_emulator legd_r2000_emulator
  legd_sim_device legd_sim_scenarios legd_testing nlohmann_json::nlohmann_json absl::flags absl::flags_parse
  legd_warnings)
add_dependencies(legd-motion-load legd)

# The daemon end to end under subscriber load (docs/performance.md): a real
# legd on the R2000 emulator, N subscribers on every stream and the live view.
add_executable(legd-load daemon_load.cc)
target_link_libraries(legd-load PRIVATE legd_daemon_probe legd_client legd_r2000_emulator legd_sim_device
  legd_sim_scenarios legd_testing absl::flags absl::flags_parse legd_warnings)
add_dependencies(legd-load legd)
