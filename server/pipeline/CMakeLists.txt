add_library(legd_pipeline STATIC perception_pipeline.cc sensor_rig.cc)
target_include_directories(legd_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_pipeline PUBLIC legd_perception legd_tracking PRIVATE legd_warnings)
