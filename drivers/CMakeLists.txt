add_subdirectory(net)
add_subdirectory(bag)
add_subdirectory(r2000)
