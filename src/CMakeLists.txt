# One target per layer; each layer's folder lists its own sources.
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(scene)
add_subdirectory(io)
if(PHASESPACE_FUZZ)
  return()  # the fuzz targets reach the scene parser and the PNG reader only
endif()
add_subdirectory(compare)
add_subdirectory(render)
add_subdirectory(plot)
add_subdirectory(app)
