target_sources(wflab PRIVATE suggest.cpp)
