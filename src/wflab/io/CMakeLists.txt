target_sources(wflab PRIVATE checkpoint.cpp)
