add_subdirectory(bag)
