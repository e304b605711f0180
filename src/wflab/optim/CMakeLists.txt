target_sources(wflab PRIVATE steady_optimizer.cpp moving_optimum.cpp)
