# One folder a concern; each folder's CMakeLists.txt adds its sources to tetmesh_core and
# its X_test.cpp files to tetmesh_unit_tests.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(locate)
add_subdirectory(surface)
add_subdirectory(sizing)
add_subdirectory(mesh)
add_subdirectory(quality)
add_subdirectory(topology)
add_subdirectory(smoothing)
add_subdirectory(optimize)
add_subdirectory(io)
add_subdirectory(generation)
