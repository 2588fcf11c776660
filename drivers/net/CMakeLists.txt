# POSIX sockets for the device drivers and emulators.
add_library(legd_net STATIC socket.cc read_dating.cc)
target_include_directories(legd_net PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_net PUBLIC legd_base absl::statusor absl::time PRIVATE absl::strings legd_warnings)
