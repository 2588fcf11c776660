add_library(legd_train STATIC
  train/augmentation.cc
  train/cluster_resampler.cc
  train/cross_validation.cc
  train/labelled_clusters.cc
  train/model_adaptation.cc
  train/recording_map.cc
  train/roc.cc
  train/scan_odometry.cc
  train/self_labeller.cc
  train/svdd_trainer.cc
)
target_include_directories(legd_train PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_train PUBLIC legd_perception legd_bag legd_pipeline PRIVATE absl::strings
  absl::flat_hash_map legd_warnings)

add_executable(legd-train train/legd_train_main.cc)
target_link_libraries(legd-train PRIVATE legd_train legd_eval legd_core legd_model_store legd_version
  absl::flags absl::flags_parse absl::flags_usage absl::str_format legd_warnings)
add_subdirectory(eval)
add_subdirectory(sim)
