# Warnings for project code only: generated protobuf code and third-party
# headers are not ours to fix, so they never get -Werror.
add_library(legd_warnings INTERFACE)
target_compile_options(legd_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
  -Wnon-virtual-dtor -Wno-unused-parameter)
if(LEGD_WERROR)
  target_compile_options(legd_warnings INTERFACE -Werror)
endif()
