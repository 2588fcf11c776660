add_library(legd_evaluation STATIC clear_mot.cc)
target_include_directories(legd_evaluation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_evaluation PUBLIC legd_tracking Eigen3::Eigen PRIVATE legd_warnings)
