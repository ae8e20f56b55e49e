# lib/ in layers, each folder using only the ones above it in this list
# (README.md, "Source layout"; scripts/check-layers.sh checks the files):
#   common/      status and the private helpers every file shares
#   numerics/    dense kernels, the banded track solver, the CHOLMOD shell
#   models/      vehicle, track handle, rail FE, contact, coupler, irregularity
#   control/     brake control and brake heat, behind brake.h
#   integrator/  the integrator: its rooms below, lifecycle and entry points on top
lib_sources = files(
  'common/status.c',
  'common/keys.c',
  'numerics/dense.c',
  'numerics/band_solver.c',
  'numerics/sparse_solver.c',
  'models/vehicle.c',
  'models/track.c',
  'models/rail_fe.c',
  'models/contact.c',
  'models/coupler.c',
  'models/irregularity.c',
  'models/track_resistance.c',
  'control/brake_control.c',
  'control/brake_heat.c',
  'integrator/integrator.c',
  'integrator/integrator_options.c',
  'integrator/integrator_keys.c',
  'integrator/integrator_init.c',
  'integrator/integrator_response.c',
  'integrator/integrator_wheels.c',
  'integrator/integrator_step.c',
  'integrator/track_newmark.c',
  'integrator/integrator_energy.c',
  'integrator/integrator_query.c',
  'integrator/integrator_supports.c',
  'integrator/integrator_brake.c',
  'integrator/integrator_common.c',
  'integrator/rail_law.c',
  'integrator/rail_loads.c',
  'integrator/rail_response.c',
)
lib_inc = include_directories('common', 'numerics', 'models', 'control', 'integrator')

version_script = meson.current_source_dir() / 'vtbrake.map'

libvtbrake = both_libraries('vtbrake', lib_sources,
  include_directories : [inc, lib_inc],
  c_args : ['-DVTB_BUILDING_LIBRARY'],
  dependencies : [cholmod_dep, m_dep],
  gnu_symbol_visibility : 'hidden',
  link_args : ['-Wl,--version-script=' + version_script],
  link_depends : version_script,
  # -O3 vectorises the O(N) track loops of the time step (measured in bench/)
  override_options : ['optimization=3'],
  version : meson.project_version(),
  soversion : lib_soversion,
  install : true)

install_headers('../include/vtbrake.h')

vtbrake_dep = declare_dependency(link_with : libvtbrake.get_shared_lib(),
                                 include_directories : inc)
# Tests of internal (hidden) functions link the static library.
vtbrake_internal_dep = declare_dependency(link_with : libvtbrake.get_static_lib(),
                                          include_directories : [inc, lib_inc],
                                          dependencies : [cholmod_dep, m_dep])

pkg = import('pkgconfig')
pkg.generate(libvtbrake.get_shared_lib(),
  name : 'vtbrake',
  filebase : 'vtbrake',
  description : 'Railway vehicle braking on a grade coupled to a flexible track')

# No file of lib/ calls into a file that calls it, nor into a folder above
# its own (scripts/check-layers.sh: nm on the shared library's objects, each
# undefined symbol joined to its definition, no cycle in that graph).
test('check_layers', find_program('../scripts/check-layers.sh'),
  args : [meson.project_build_root()],
  depends : libvtbrake.get_shared_lib(),
  suite : ['layers'],
  timeout : 60)
