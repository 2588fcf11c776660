# Debian's rosbag_storageConfig.cmake needs the ament Python module and its
# pkg-config file needs pluginlib.pc, which Debian does not ship; so the
# library is located by hand (engineering-style.md has the checked line).
set(_legd_rosbag_libs rosbag_storage roscpp_serialization rostime cpp_common console_bridge
  boost_filesystem)
set(_legd_rosbag_paths)
foreach(lib ${_legd_rosbag_libs})
  find_library(LEGD_LIB_${lib} NAMES ${lib} REQUIRED)
  list(APPEND _legd_rosbag_paths ${LEGD_LIB_${lib}})
endforeach()
find_path(LEGD_ROSBAG_INCLUDE rosbag/bag.h REQUIRED)
add_library(legd_rosbag INTERFACE)
target_include_directories(legd_rosbag SYSTEM INTERFACE ${LEGD_ROSBAG_INCLUDE}
  /usr/include/pluginlib /usr/include/class_loader /usr/include/ament_index_cpp
  /usr/include/rcutils /usr/include/rcpputils)
target_link_libraries(legd_rosbag INTERFACE ${_legd_rosbag_paths})
