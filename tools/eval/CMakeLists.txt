add_library(legd_eval STATIC closed_loop_run.cc cluster_evaluation.cc dataset_loader.cc evaluation_run.cc
  sim_dataset.cc)
target_include_directories(legd_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_eval PUBLIC legd_bag legd_mcap legd_mcap_source legd_sim legd_sim_scenarios legd_evaluation legd_pipeline legd_tracking legd_perception
  legd_following legd_model_store legd_train
  PRIVATE absl::strings absl::str_format legd_warnings)

add_executable(legd-eval legd_eval_main.cc)
target_link_libraries(legd-eval PRIVATE legd_eval legd_core legd_model_store absl::flags
  absl::flags_parse absl::flags_usage absl::str_format nlohmann_json::nlohmann_json legd_warnings)
