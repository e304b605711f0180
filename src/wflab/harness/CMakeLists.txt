target_sources(wflab PRIVATE open_loop.cpp)
