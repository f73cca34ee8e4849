# One target per layer; each layer's folder lists its own sources.
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(render)
add_subdirectory(plot)
add_subdirectory(app)
