# The bugs the robustness tests found that are fixed since
# (robustness/fixed_bugs.txt): their KNOWN_BUG() checks are plain checks
# (tests/common/vtb_check.c), their --bug tests ordinary ones.
fs = import('fs')
fixed_bugs = []
foreach line : fs.read('robustness/fixed_bugs.txt').split('\n')
  id = line.split('#')[0].strip()
  if id != ''
    fixed_bugs += id
  endif
endforeach
# The harness every C test links: checks, known bugs, the paper's case.
subdir('common')
# Unit tests of the physics pieces (vehicle, track, contact, solver, validation).
subdir('unit')
# Whole-run physics tests of the coupled simulation.
subdir('physics')
# Installation, exported symbols and consumer programs.
subdir('install')
subdir('irregularity')
# The paper's studies: the driver's quick mode writes every study's data.
subdir('studies')
# Embedding in a bridge model: support forces and base motion.
subdir('bridge')
subdir('track_bridge')
# The reference structure model (libvtbstruct).
subdir('structure')
# The Python binding (ctypes).
subdir('python')
# Robustness: hostile input, threads, long runs.
subdir('robustness')
