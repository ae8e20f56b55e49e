# tests/common: the harness every C test links (vtb_test_dep): the checks
# and the known-bug mechanism (vtb_check.h), the one builder of the paper's
# case (paper_case.h), the key APIs behind one signature (key_api.h) and,
# header-only so that bench/ includes it too, a small dense solve
# (dense_solve.h).
# It calls the public API only and links against nothing: each test brings
# the library it tests (vtbrake_dep or vtbrake_internal_dep) after it.
vtb_test_lib = static_library('vtbtest', 'vtb_check.c', 'paper_case.c', 'key_api.c',
  include_directories : inc,
  c_args : ['-DVTB_FIXED_BUGS="' + ' '.join(fixed_bugs) + '"'])
vtb_test_dep = declare_dependency(link_with : vtb_test_lib,
  include_directories : include_directories('.'))
