target_sources(wflab PRIVATE error.cpp)
