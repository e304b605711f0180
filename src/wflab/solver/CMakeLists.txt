target_sources(wflab PRIVATE solver_options.cpp linear_solver.cpp klu_solver.cpp eigen_sparse_lu.cpp gmres_block_solver.cpp ilu0.cpp amg.cpp cholmod_factor.cpp)
