# One library per folder, in layer order: each links only the layers before it, and sees only
# the headers of what it links (phasespace_include_root), so an upward #include does not
# compile. scripts/check_layers.py checks the same order over the #include lines (a ctest test).

# phasespace_include_root(<target> <folder>): <target>, and every target that links it, includes
# the headers of src/<folder> as "<folder>/name.h", through a root that holds that folder alone.
function(phasespace_include_root target folder)
  set(root ${PROJECT_BINARY_DIR}/include_roots/${folder})
  if(NOT IS_SYMLINK ${root}/${folder})
    file(MAKE_DIRECTORY ${root})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src/${folder} ${root}/${folder} SYMBOLIC)
  endif()
  get_target_property(type ${target} TYPE)
  # installed, the headers of every folder are under include/phasespace/<folder>
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE $<BUILD_INTERFACE:${root}>
                               $<INSTALL_INTERFACE:include/phasespace>)
  else()
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}>
                               $<INSTALL_INTERFACE:include/phasespace>)
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(toml)
add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(text)
add_subdirectory(render)
add_subdirectory(plot)
add_subdirectory(figure)
add_subdirectory(animation)
add_subdirectory(compare)
add_subdirectory(golden)
add_subdirectory(session)
add_subdirectory(server)  # the fuzz build takes only its request checks
if(PHASESPACE_FUZZ)
  return()  # the fuzz targets reach the parsers (scene, --set, PNG, golden manifest, commands, requests)
endif()
add_subdirectory(app)
include(${CMAKE_CURRENT_SOURCE_DIR}/install.cmake)
