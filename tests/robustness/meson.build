# tests/robustness: bad input, hostile input, threads and long runs
# (docs/robustness.md says what each test guards).  Public API only, except
# test_alloc_failure, which links the static library to inject allocation
# failures.  Fast tests are also in the 'valgrind' suite.
#
# Known library bugs: a test checks a known bug with KNOWN_BUG()
# (tests/common/vtb_check.h), reported without failing; the variants
# "--bug <id>" below count it and are should_fail until the bug is fixed.
# When one of them passes unexpectedly, the bug is fixed: add its id to
# fixed_bugs.txt (its checks become plain checks, its tests ordinary ones).
# tests/meson.build reads fixed_bugs.txt into `fixed_bugs`; the harness of
# tests/common is built with it, the fuzz harness gets it as ROB_FIXED_BUGS.

vtbrake_header = meson.project_source_root() / 'include' / 'vtbrake.h'
fuzz_fixed_args = ['-DROB_FIXED_BUGS="' + ' '.join(fixed_bugs) + '"']

api_walk = executable('test_api_walk', 'test_api_walk.c',
  dependencies : [vtb_test_dep, vtbrake_dep, m_dep])
test('api_walk', api_walk, args : [vtbrake_header],
  suite : ['robustness', 'valgrind'], timeout : 120)

known_bugs = {
  # id : program
  'getter-message' : api_walk,
  'nonfinite-accepted' : api_walk,
  'support-motion-overflow' : api_walk,
  'polach-nan' : api_walk,
  'hertz-inf' : api_walk,
  'generate-nan' : api_walk,
}
foreach id, exe : known_bugs
  test('bug_' + id, exe, args : [vtbrake_header, '--bug', id],
    suite : ['robustness', 'known-bugs'], should_fail : id not in fixed_bugs, timeout : 120)
endforeach

edge_cases = executable('test_edge_cases', 'test_edge_cases.c',
  dependencies : [vtb_test_dep, vtbrake_dep, m_dep])
test('edge_cases', edge_cases, suite : ['robustness'], timeout : 300)
test('bug_low-speed-brake-onset', edge_cases, args : ['--bug', 'low-speed-brake-onset'],
  suite : ['robustness', 'known-bugs'],
  should_fail : 'low-speed-brake-onset' not in fixed_bugs, timeout : 300)

# Threads: bit-identical results from 8 concurrent integrators.  Suite
# 'tsan' is what .ci/run runs in its ThreadSanitizer build.
threads = executable('test_threads', 'test_threads.c',
  dependencies : [vtb_test_dep, vtbrake_dep, m_dep, thread_dep])
test('threads', threads, suite : ['robustness', 'tsan'], timeout : 600)
test('threads_short', threads, args : ['--steps', '150'], suite : ['valgrind'], timeout : 120)

determinism = executable('test_determinism', 'test_determinism.c',
  dependencies : [vtb_test_dep, vtbrake_dep, m_dep])
test('determinism', determinism, suite : ['robustness'], timeout : 300)

# 20 km at 50 m/s: 2 million steps, about a minute natively.  Suite 'long'
# lets the sanitizer stage of .ci/run leave it out.
long_run = executable('test_long_run', 'test_long_run.c',
  dependencies : [vtb_test_dep, vtbrake_dep, m_dep])
test('long_run', long_run, suite : ['robustness', 'long'], timeout : 900)

# Allocation failures: the static library with malloc, calloc, realloc and
# free wrapped at link time, CHOLMOD through SuiteSparse_config.
ssconfig = cc.find_library('suitesparseconfig', required : false)
alloc_args = ['-Wl,--wrap=malloc', '-Wl,--wrap=calloc', '-Wl,--wrap=realloc',
              '-Wl,--wrap=free']
alloc_failure = executable('test_alloc_failure', 'test_alloc_failure.c',
  c_args : ssconfig.found() ? ['-DVTB_HAVE_SUITESPARSE_CONFIG'] : [],
  link_args : alloc_args,
  dependencies : [vtb_test_dep, vtbrake_internal_dep, ssconfig, m_dep])
test('alloc_failure', alloc_failure, suite : ['robustness', 'valgrind'], timeout : 300)
test('bug_nomem-status', alloc_failure, args : ['--bug', 'nomem-status'],
  suite : ['robustness', 'known-bugs'], should_fail : 'nomem-status' not in fixed_bugs,
  timeout : 300)

# The fuzz harness (fuzz/fuzz_vtbrake.c) without libFuzzer: a replay main
# runs it on the committed corpus with the same known-bug tolerance the
# fuzzing run uses (must pass), and strictly on the reproducer of each bug
# in fuzz/regressions/<id>/ (should_fail until the bug is fixed and listed
# in fixed_bugs.txt).
fuzz_src = files('../../fuzz/fuzz_vtbrake.c', '../../fuzz/replay_main.c')
fuzz_root = meson.project_source_root() / 'fuzz'
fuzz_replay = executable('fuzz_replay', fuzz_src,
  c_args : fuzz_fixed_args + ['-DVTB_FUZZ_TOLERATE_KNOWN'], dependencies : [vtbrake_dep, m_dep])
test('fuzz_replay', fuzz_replay, args : [fuzz_root / 'corpus'],
  suite : ['robustness', 'fuzz', 'valgrind'], timeout : 600)
fuzz_replay_strict = executable('fuzz_replay_strict', fuzz_src, c_args : fuzz_fixed_args,
  dependencies : [vtbrake_dep, m_dep])
foreach id : ['nonfinite-accepted', 'support-motion-overflow', 'polach-nan', 'hertz-inf',
              'generate-nan']
  test('bug_' + id + '_fuzz', fuzz_replay_strict, args : [fuzz_root / 'regressions' / id],
    suite : ['robustness', 'known-bugs'], should_fail : id not in fixed_bugs, timeout : 120)
endforeach

# The case-file parser's harness (fuzz/fuzz_case.c, tools/case.c) replayed
# on its corpus, fuzz/corpus-case/.
fuzz_case_replay = executable('fuzz_case_replay',
  files('../../fuzz/fuzz_case.c', '../../fuzz/replay_main.c'),
  dependencies : [vtb_case_dep])
test('fuzz_case_replay', fuzz_case_replay, args : [fuzz_root / 'corpus-case'],
  suite : ['robustness', 'fuzz', 'valgrind'], timeout : 120)
