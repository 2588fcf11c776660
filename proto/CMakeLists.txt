# All generated protobuf and gRPC code lives in this one library target.
set(LEGD_PROTOS
  legd/v1/field_rules.proto
  legd/v1/perception.proto
  legd/v1/leg_model.proto
  legd/v1/tracking.proto
  legd/v1/following.proto
  legd/v1/sources.proto
  legd/v1/motors.proto
  legd/v1/recording.proto
  legd/v1/config.proto
  legd/v1/scenario.proto
  legd/v1/daemon.proto
  legd/v1/streams.proto
  legd/v1/perception_service.proto
  legd/v1/following_service.proto
  legd/v1/live_view.proto
  grpc/health/v1/health.proto
)
set(LEGD_GRPC_PROTOS
  legd/v1/daemon.proto
  legd/v1/perception_service.proto
  legd/v1/following_service.proto
  grpc/health/v1/health.proto
)

set(_gen ${CMAKE_CURRENT_BINARY_DIR})
# Any proto may import another, so each regenerates when any changes.
list(TRANSFORM LEGD_PROTOS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE LEGD_PROTOS_ABS)
set(_srcs)
foreach(p ${LEGD_PROTOS})
  get_filename_component(_dir ${p} DIRECTORY)
  get_filename_component(_name ${p} NAME_WE)
  set(_out ${_gen}/${_dir}/${_name}.pb.cc ${_gen}/${_dir}/${_name}.pb.h)
  set(_plugin_args)
  if(p IN_LIST LEGD_GRPC_PROTOS)
    list(APPEND _out ${_gen}/${_dir}/${_name}.grpc.pb.cc ${_gen}/${_dir}/${_name}.grpc.pb.h)
    set(_plugin_args --grpc_out=${_gen} --plugin=protoc-gen-grpc=${GRPC_CPP_PLUGIN})
  endif()
  add_custom_command(
    OUTPUT ${_out}
    COMMAND protobuf::protoc --cpp_out=${_gen} ${_plugin_args}
            -I ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${p}
    DEPENDS ${LEGD_PROTOS_ABS} protobuf::protoc
    COMMENT "protoc ${p}")
  list(FILTER _out INCLUDE REGEX "\\.cc$")
  list(APPEND _srcs ${_out})
endforeach()

# google.rpc.Status and its error details (ErrorInfo, BadRequest), which
# legd's errors carry: the .proto files of Debian's googleapis package
# (golang-github-gogo-googleapis-dev ships them; only their go_package
# differs from upstream, and C++ does not read it).
find_path(LEGD_GOOGLEAPIS_DIR google/rpc/error_details.proto
  PATHS /usr/share/gocode/src/github.com/gogo/googleapis NO_DEFAULT_PATH REQUIRED)
foreach(p google/rpc/status.proto google/rpc/error_details.proto)
  get_filename_component(_dir ${p} DIRECTORY)
  get_filename_component(_name ${p} NAME_WE)
  set(_out ${_gen}/${_dir}/${_name}.pb.cc ${_gen}/${_dir}/${_name}.pb.h)
  add_custom_command(
    OUTPUT ${_out}
    COMMAND protobuf::protoc --cpp_out=${_gen} -I ${LEGD_GOOGLEAPIS_DIR} ${LEGD_GOOGLEAPIS_DIR}/${p}
    DEPENDS ${LEGD_GOOGLEAPIS_DIR}/${p} protobuf::protoc
    COMMENT "protoc ${p}")
  list(FILTER _out INCLUDE REGEX "\\.cc$")
  list(APPEND _srcs ${_out})
endforeach()

add_library(legd_proto STATIC ${_srcs})
target_include_directories(legd_proto PUBLIC ${_gen})
target_link_libraries(legd_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

# The schema's companions: strict text-format loading, the checker of the
# (rules) options, for every config and scenario message (the daemon's,
# the simulation's), and legd's JSON printing. Nothing of the daemon's.
add_library(legd_proto_config STATIC config_rules.cc oneof_copy.cc proto_json.cc text_config.cc
  uri_fields.cc)
target_include_directories(legd_proto_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_proto_config PUBLIC legd_proto absl::status absl::strings
  PRIVATE legd_base legd_warnings)

# The API's error details (google.rpc.ErrorInfo, BadRequest) on absl::Status
# and in gRPC's status trailer: attached by the server, read by clients.
add_library(legd_status_details STATIC grpc_status.cc status_details.cc)
target_include_directories(legd_status_details PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(legd_status_details PUBLIC legd_proto absl::status gRPC::grpc++ PRIVATE absl::strings legd_warnings)
