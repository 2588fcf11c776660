add_executable(legd-sim legd_sim_main.cc)
target_link_libraries(legd-sim PRIVATE legd_eval legd_bag legd_sim_scenarios absl::flags absl::flags_parse
  absl::flags_usage legd_warnings)
