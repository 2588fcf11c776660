add_library(legd_client STATIC
  bash_completion.cc
  config_patch.cc
  connection_options.cc
  frame_text.cc
  legd_client.cc
  mount_check.cc
  result_json.cc
  status_text.cc
  track_region.cc
)
target_include_directories(legd_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_client
  PUBLIC legd_proto legd_status_details gRPC::grpc++ absl::status absl::statusor absl::time
  PRIVATE absl::strings absl::str_format absl::synchronization legd_proto_config legd_warnings
  PUBLIC nlohmann_json::nlohmann_json)

add_executable(legctl legctl_main.cc)
target_link_libraries(legctl PRIVATE legd_client legd_version absl::flags absl::flags_parse
  absl::flags_reflection absl::flags_usage legd_warnings)
