# Benchmarks: measured, never asserted.  Run: build/bench/bench_step
bench_step = executable('bench_step', 'bench_step.c',
  dependencies : [vtbrake_internal_dep, m_dep])
# The mesh-convergence study of docs/rail-mesh.md (prints its tables)
# (its least-squares fit uses the tests' dense solve, tests/common/dense_solve.h)
rail_mesh_study = executable('rail_mesh_study', 'rail_mesh_study.c',
  include_directories : include_directories('../tests/common'),
  dependencies : [vtbrake_dep, m_dep])
# What a bridge host's calls cost on the long track (docs/bridge.md section 4)
bench_bridge = executable('bench_bridge', 'bench_bridge.c',
  dependencies : [vtbrake_dep, m_dep])
