# Scans fed by clients (ingest://, Perception.PublishScans) as a scan source.
add_library(legd_ingest_source STATIC ingest_source.cc)
target_include_directories(legd_ingest_source PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_ingest_source PUBLIC legd_source PRIVATE absl::strings legd_warnings)
