target_sources(wflab PRIVATE)
