add_subdirectory(net)
add_subdirectory(bag)
add_subdirectory(r2000)
add_subdirectory(roboclaw)
