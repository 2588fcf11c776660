# Hokuyo SCIP 2.0 (UST-10LX/20LX, UTM-30LX-EW over TCP): the protocol layer,
# pure over bytes, shared by the driver and the emulator.
add_library(legd_hokuyo STATIC scan_command.cc scip_codec.cc scip_framer.cc scip_reply.cc)
target_include_directories(legd_hokuyo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_hokuyo PUBLIC legd_perception absl::status absl::statusor absl::span absl::strings
  absl::time PRIVATE absl::str_format legd_warnings)
