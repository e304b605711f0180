target_sources(wflab PRIVATE grid.cpp layout.cpp mixing_length.cpp)
