target_sources(wflab PRIVATE linear_solver.cpp klu_solver.cpp eigen_sparse_lu.cpp gmres_block_solver.cpp)
