add_subdirectory(orbitctl)
