target_sources(wflab PRIVATE estimator.cpp faults.cpp closed_loop.cpp metrics.cpp loads.cpp run.cpp run_summary.cpp bench_record.cpp)
