target_sources(wflab PRIVATE settings.cpp registry.cpp greedy.cpp fixed.cpp filters.cpp esc.cpp)
