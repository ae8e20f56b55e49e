# tests/unit: unit tests of the physics pieces.  Each is a small C11
# program that prints its checks and exits non-zero on a failed one.
# Tests of hidden internals link the static library (vtbrake_internal_dep);
# tests of the public API link the shared library (vtbrake_dep); all link
# the harness of tests/common (vtb_test_dep).

unit_tests = {
  'test_sparse_solver' : vtbrake_internal_dep,
  'test_vehicle' : vtbrake_dep,
  'test_polach' : vtbrake_internal_dep,
  'test_track_fe' : vtbrake_internal_dep,
  'test_hetenyi' : vtbrake_internal_dep,
  'test_rail_mesh' : vtbrake_internal_dep,
  'test_validation' : vtbrake_dep,
  # the key descriptions against the setters and getters (issue 23)
  'test_keys' : vtbrake_dep,
  # regression tests of bugs found by the tests above
  'test_long_track_default' : vtbrake_dep,
  'test_spd_singular' : vtbrake_internal_dep,
  # the track's two-band solve against CHOLMOD's full solve
  'test_track_solve' : vtbrake_internal_dep,
  # the history a step's update leaves ready against the step's own
  'test_track_history' : vtbrake_internal_dep,
}

foreach name, dep : unit_tests
  exe = executable(name, name + '.c',
    dependencies : [vtb_test_dep, dep, m_dep],
    build_by_default : true)
  test(name, exe, suite : ['unit', 'valgrind'], timeout : 60)
endforeach

