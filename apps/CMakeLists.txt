add_subdirectory(throng)
