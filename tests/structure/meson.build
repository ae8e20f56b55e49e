# tests/structure: libvtbstruct, the reference structure model (issue 25,
# docs/structures.md): its statics against closed forms, and coupled to
# the track through libvtbrake's public support calls.
struct_tests = {
  'test_struct_statics' : [['structure', 'valgrind'], 60],
}
foreach name, spec : struct_tests
  exe = executable(name, name + '.c',
    include_directories : include_directories('../bridge'),
    dependencies : [vtb_test_dep, vtbstruct_dep, m_dep])
  test(name, exe, suite : spec[0], timeout : spec[1])
endforeach
