# Fuzzing (issue 6, section 4). Each target is one LLVMFuzzerTestOneInput source with a seed
# corpus in corpus/<name>/. Two builds of it:
#   replay_<name>  normal compiler, in every test build: CTest's fuzz_replay_<name> runs each
#                  corpus file through the target once (a crash or sanitizer report fails it);
#   fuzz_<name>    clang + libFuzzer, with -DTETMESH_FUZZ=ON (scripts/run_fuzzers.sh runs them).
# Adding a reader: put seeds in corpus/<name>/ and add one line below.

# tetmesh_add_fuzz_target(<name> <source> [LIBS <libraries>...] [DEFINITIONS <definitions>...])
function(tetmesh_add_fuzz_target name source)
  cmake_parse_arguments(PARSE_ARGV 2 ARG "" "" "LIBS;DEFINITIONS")
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(NOT IS_DIRECTORY ${corpus})
    message(FATAL_ERROR "fuzz target ${name}: no seed corpus folder ${corpus}")
  endif()
  if(TETMESH_BUILD_TESTS)
    add_executable(replay_${name} replay_main.cpp ${source})
    target_link_libraries(replay_${name} PRIVATE ${ARG_LIBS})
    target_compile_definitions(replay_${name} PRIVATE ${ARG_DEFINITIONS})
    add_test(NAME fuzz_replay_${name} COMMAND replay_${name} ${corpus})
    set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 300)
  endif()
  if(TETMESH_FUZZ)
    add_executable(fuzz_${name} ${source})
    target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
    target_compile_definitions(fuzz_${name} PRIVATE ${ARG_DEFINITIONS})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_all fuzz_${name})
    set_property(GLOBAL APPEND PROPERTY TETMESH_FUZZ_TARGETS "${name}")
  endif()
endfunction()

# A volume-mesh reader of the C API, selected by file extension (tetmesh_read dispatches on it).
function(tetmesh_add_volume_reader_fuzzer name extension)
  tetmesh_add_fuzz_target(${name} volume_file_fuzzer.cpp LIBS tetmesh
                          DEFINITIONS "TETMESH_FUZZ_EXTENSION=\"${extension}\"")
endfunction()

# A closed-surface reader of core/io, selected by file extension.
function(tetmesh_add_surface_reader_fuzzer name extension)
  tetmesh_add_fuzz_target(${name} surface_file_fuzzer.cpp LIBS tetmesh_core
                          DEFINITIONS "TETMESH_FUZZ_EXTENSION=\"${extension}\"")
endfunction()

if(TETMESH_FUZZ)
  add_custom_target(fuzz_all)
endif()

# ---- the targets: one per reader family ----
tetmesh_add_volume_reader_fuzzer(medit_ascii .mesh)
tetmesh_add_volume_reader_fuzzer(medit_binary .meshb)
tetmesh_add_fuzz_target(tetgen_files tetgen_files_fuzzer.cpp LIBS tetmesh)
tetmesh_add_surface_reader_fuzzer(surface_off .off)
tetmesh_add_surface_reader_fuzzer(surface_stl .stl)
tetmesh_add_surface_reader_fuzzer(surface_obj .obj)
tetmesh_add_fuzz_target(create_arrays create_arrays_fuzzer.cpp LIBS tetmesh)
# The CFD formats, each through tetmesh_read's dispatch on the extension.
tetmesh_add_volume_reader_fuzzer(gmsh_msh .msh)
tetmesh_add_volume_reader_fuzzer(su2 .su2)
tetmesh_add_volume_reader_fuzzer(ugrid .ugrid)
tetmesh_add_volume_reader_fuzzer(ugrid_b8 .b8.ugrid)
tetmesh_add_volume_reader_fuzzer(ugrid_lb8 .lb8.ugrid)
tetmesh_add_volume_reader_fuzzer(vtu .vtu)
if(TETMESH_WITH_CGNS)
  tetmesh_add_volume_reader_fuzzer(cgns .cgns)
endif()
# Medit .sol holds nodal fields, not a mesh: its own source.
tetmesh_add_fuzz_target(medit_sol medit_sol_fuzzer.cpp LIBS tetmesh_core)

# The list scripts/run_fuzzers.sh reads: one target name a line.
if(TETMESH_FUZZ)
  get_property(_fuzz_targets GLOBAL PROPERTY TETMESH_FUZZ_TARGETS)
  list(JOIN _fuzz_targets "\n" _fuzz_lines)
  file(WRITE ${PROJECT_BINARY_DIR}/fuzz_targets.txt "${_fuzz_lines}\n")
endif()
