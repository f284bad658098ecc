include(GoogleTest)
# Unit tests of lib/ (engine, experiment runner).
add_subdirectory(lib)
# Unit tests of stats/ (statistics library and its CLI).
add_subdirectory(stats)
