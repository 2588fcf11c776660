# The perception core: pure computation, no I/O, threads, clocks or gRPC.
find_package(ZLIB REQUIRED)
add_library(legd_perception STATIC
  cluster_features.cc
  geometric_classifier.cc
  leg_classifier_factory.cc
  leg_detector.cc
  model_codec.cc
  scan_decimation.cc
  scan_segmenter.cc
  shadow_filter.cc
  shape_features.cc
  svdd/density_weight.cc
  svdd/kernel.cc
  svdd/smo_solver.cc
  svdd/svdd_classifier.cc
)
target_include_directories(legd_perception PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_perception
  PUBLIC legd_base legd_proto Eigen3::Eigen absl::status absl::statusor absl::span absl::time
  PRIVATE absl::strings ZLIB::ZLIB legd_warnings)
