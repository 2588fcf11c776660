# The list of every source and motor kind legd ships (one line each).
add_library(legd_builtin_drivers STATIC builtin_drivers.cc)
target_link_libraries(legd_builtin_drivers
  PUBLIC legd_source legd_motors
  PRIVATE legd_bag_source legd_mcap_source legd_r2000_source legd_sick_source legd_hokuyo_source legd_ingest_source legd_roboclaw legd_sim_source
          legd_warnings)
