target_sources(wflab PRIVATE estimator.cpp closed_loop.cpp metrics.cpp loads.cpp run.cpp run_summary.cpp bench_record.cpp)
