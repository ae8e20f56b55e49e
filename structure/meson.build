# libvtbstruct: the reference structure model (decks on bearings) that
# ships with the tools, kept out of libvtbrake's core (docs/structures.md).
# A host of libvtbrake's public support calls only; a shared library so
# that Python reaches it through ctypes as it reaches libvtbrake.
struct_version_script = meson.current_source_dir() / 'vtbstruct.map'
libvtbstruct = shared_library('vtbstruct', files('deck.c', 'coupling.c'),
  include_directories : [inc, include_directories('.')],
  c_args : ['-DVTBS_BUILDING_LIBRARY'],
  dependencies : [vtbrake_dep, m_dep],
  gnu_symbol_visibility : 'hidden',
  link_args : ['-Wl,--version-script=' + struct_version_script],
  link_depends : struct_version_script,
  version : '0.1.0',
  soversion : '0',
  install : true)
install_headers('vtbstruct.h')
vtbstruct_dep = declare_dependency(link_with : libvtbstruct,
                                   include_directories : [inc, include_directories('.')],
                                   dependencies : [vtbrake_dep])
pkg.generate(libvtbstruct,
  name : 'vtbstruct',
  filebase : 'vtbstruct',
  requires : 'vtbrake',
  version : '0.1.0',
  description : 'Reference bridge-deck model coupled to libvtbrake through its support calls')
