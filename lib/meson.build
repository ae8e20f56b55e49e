lib_sources = files(
  'status.c',
  'sparse_solver.c',
  'dense.c',
  'vehicle.c',
  'track.c',
  'contact.c',
  'coupler.c',
  'integrator.c',
  'integrator_options.c',
  'integrator_init.c',
  'integrator_response.c',
  'integrator_wheels.c',
  'integrator_step.c',
  'integrator_energy.c',
  'integrator_query.c',
  'integrator_supports.c',
  'brake_keys.c',
  'brake_control.c',
  'brake_heat.c',
  'irregularity.c',
  'track_resistance.c',
  'rail_law.c',
  'rail_loads.c',
  'rail_response.c',
)

version_script = meson.current_source_dir() / 'vtbrake.map'

libvtbrake = both_libraries('vtbrake', lib_sources,
  include_directories : inc,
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
                                          include_directories : [inc, include_directories('.')],
                                          dependencies : [cholmod_dep, m_dep])

pkg = import('pkgconfig')
pkg.generate(libvtbrake.get_shared_lib(),
  name : 'vtbrake',
  filebase : 'vtbrake',
  description : 'Railway vehicle braking on a grade coupled to a flexible track')
