# RoboClaw packet serial: the pure codec, the termios port, the driver and
# the pty emulator.
add_library(legd_roboclaw STATIC packet.cc roboclaw_motors.cc serial_port.cc)
target_include_directories(legd_roboclaw PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_roboclaw PUBLIC legd_motors legd_net legd_base legd_proto_config absl::statusor absl::span absl::time
  PRIVATE absl::strings absl::str_format legd_warnings)

add_library(legd_roboclaw_emulator STATIC roboclaw_emulator.cc)
target_link_libraries(legd_roboclaw_emulator PUBLIC legd_roboclaw absl::synchronization
  PRIVATE absl::strings legd_warnings)
