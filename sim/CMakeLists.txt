# The simulated world: pure (no I/O, threads or sockets) except the
# scenario loader, which reads files.
file(GLOB LEGD_SCENARIO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.textproto)
set(_embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cc)
add_custom_command(OUTPUT ${_embedded}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/scenarios -DOUTPUT=${_embedded}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_scenarios.cmake
  DEPENDS ${LEGD_SCENARIO_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_scenarios.cmake
  COMMENT "Embedding sim/scenarios")

add_library(legd_sim STATIC lidar_simulator.cc sim_session.cc walker.cc world.cc)
target_include_directories(legd_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_sim PUBLIC legd_base legd_proto PRIVATE legd_warnings)

add_library(legd_sim_scenarios STATIC scenario_loader.cc sim_uri.cc ${_embedded})
target_link_libraries(legd_sim_scenarios PUBLIC legd_proto legd_proto_config legd_base absl::statusor
  PRIVATE legd_r2000_protocol legd_warnings)

# The world as the R2000 emulator's scene (legd's built-in simulation).
add_library(legd_sim_device STATIC sim_scene.cc)
target_link_libraries(legd_sim_device PUBLIC legd_sim legd_r2000_emulator absl::synchronization
  PRIVATE legd_warnings)

# The simulation as the default scan source (sim://), through the R2000
# driver and an in-process emulator.
add_library(legd_sim_source STATIC sim_source.cc)
target_link_libraries(legd_sim_source PUBLIC legd_sim_device legd_sim_scenarios legd_r2000_source legd_source
  PRIVATE absl::strings legd_warnings)
