# The modules, bottom to top (docs/architecture.md); each has its own include folder, so a
# module sees only the headers of the modules it links.
add_subdirectory(core)
add_subdirectory(world)
add_subdirectory(results)
add_subdirectory(nn)
add_subdirectory(pso)
add_subdirectory(fitness)
add_subdirectory(config)
add_subdirectory(sim)
add_subdirectory(experiment)
