# tests/bridge: the bridge-host interface (support forces out, support
# motion in, strong coupling through the iteration callback).  Public API
# only; each program prints what it measured against what it expected and
# exits non-zero on a failed check.  Tests that run in under a second
# natively are also in the 'valgrind' suite.
bridge_tests = {
  # name : [suites, timeout]
  'test_bridge_rigid_deck' : [['bridge', 'valgrind'], 120],
  'test_bridge_balance' : [['bridge', 'valgrind'], 120],
  'test_bridge_strong' : [['bridge'], 300],
  'test_bridge_base_motion' : [['bridge', 'valgrind'], 120],
  'test_bridge_energy' : [['bridge'], 300],
  'test_bridge_girder' : [['bridge'], 300],
  'test_bridge_range' : [['bridge', 'valgrind'], 300],
  'test_bridge_deflected_start' : [['bridge'], 300],
  'test_bridge_stand' : [['bridge'], 300],
  # the passage to standstill, VTB_OPT_STAND_HOLD_AT_REST (issue 28 item 10)
  'test_bridge_stop_hold' : [['bridge'], 300],
  # what the base work and the interface work are, with their signs (issue 23)
  'test_base_work' : [['bridge'], 120],
}
foreach name, spec : bridge_tests
  exe = executable(name, name + '.c', dependencies : [vtb_test_dep, vtbrake_dep, m_dep])
  test(name, exe, suite : spec[0], timeout : spec[1])
endforeach

# The example itself (C++, built where a C++ compiler exists) must run and
# bring the vehicle to a stop on the span.
if have_cpp
  test('example_bridge', bridge_example, args : ['--no-csv'],
    suite : ['bridge'], timeout : 300)
  test('example_bridge_strong', bridge_example, args : ['--no-csv', '--strong'],
    suite : ['bridge'], timeout : 300)
endif
