# The version comes from project(); the commit from git when the source is a
# checkout, or from -DLEGD_GIT_COMMIT_OVERRIDE= where there is no .git (the
# container build passes its GIT_COMMIT build argument); else "unknown".
set(LEGD_GIT_COMMIT_OVERRIDE "" CACHE STRING "Commit to report where the source is not a git checkout")
if(LEGD_GIT_COMMIT_OVERRIDE AND NOT LEGD_GIT_COMMIT_OVERRIDE STREQUAL "unknown")
  set(LEGD_GIT_COMMIT "${LEGD_GIT_COMMIT_OVERRIDE}")
else()
  execute_process(COMMAND git rev-parse --short=12 HEAD
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    OUTPUT_VARIABLE LEGD_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
    ERROR_QUIET RESULT_VARIABLE _legd_git_rc)
  if(NOT _legd_git_rc EQUAL 0 OR LEGD_GIT_COMMIT STREQUAL "")
    set(LEGD_GIT_COMMIT "unknown")
  endif()
endif()
configure_file(${CMAKE_SOURCE_DIR}/cmake/version.h.in
  ${CMAKE_BINARY_DIR}/generated/legd/version.h @ONLY)
add_library(legd_version INTERFACE)
target_include_directories(legd_version INTERFACE ${CMAKE_BINARY_DIR}/generated)
