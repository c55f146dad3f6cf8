# Language bindings over the C API. The Python one (ctypes, no compiled code) is tested
# against the freshly built libtetmesh.so with Debian's python3, which has numpy and pytest.
if(NOT TETMESH_BUILD_TESTS)
  return()
endif()

# /usr/bin only: a pyenv shim earlier on PATH has no numpy.
find_program(TETMESH_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT TETMESH_PYTHON)
  message(STATUS "python binding test: skipped (no /usr/bin/python3)")
  return()
endif()

execute_process(COMMAND ${TETMESH_PYTHON} -c "import numpy, pytest"
                RESULT_VARIABLE _py_modules OUTPUT_QUIET ERROR_QUIET)
if(NOT _py_modules EQUAL 0)
  message(STATUS "python binding test: skipped (${TETMESH_PYTHON} lacks numpy or pytest)")
  return()
endif()

set(_py_env
    "TETMESH_LIBRARY=$<TARGET_FILE:tetmesh>"
    "TETMESH_TEST_DATA_DIR=${TETMESH_TEST_DATA_DIR}"
    "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}/python"
    "PYTHONDONTWRITEBYTECODE=1")

# An ASan-instrumented .so cannot be dlopen'ed into an uninstrumented python ("ASan runtime
# does not come first"): preload the runtime, and ignore python's own leaks at exit.
# libstdc++ is preloaded too: ASan resolves the real __cxa_throw once, at startup, and python
# itself does not link libstdc++, so the library's first (caught) C++ exception would hit
# "CHECK failed: real___cxa_throw != 0". Probe at configure time that python + numpy +
# pytest start under the preload; skip the test if not.
if(TETMESH_SANITIZERS MATCHES "address")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE _asan_rt OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE _stdcxx OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  set(_asan_env "LD_PRELOAD=${_asan_rt}:${_stdcxx}" "ASAN_OPTIONS=detect_leaks=0")
  set(_asan_ok 1)
  # -print-file-name echoes the bare name when it finds nothing (e.g. clang's runtime is
  # named differently): then there is nothing to preload and the test is skipped.
  if(IS_ABSOLUTE "${_asan_rt}" AND EXISTS "${_asan_rt}" AND IS_ABSOLUTE "${_stdcxx}" AND EXISTS "${_stdcxx}")
    execute_process(COMMAND ${CMAKE_COMMAND} -E env ${_asan_env}
                            ${TETMESH_PYTHON} -c "import numpy, pytest"
                    RESULT_VARIABLE _asan_ok OUTPUT_QUIET ERROR_QUIET)
  endif()
  if(NOT _asan_ok EQUAL 0)
    message(STATUS "python binding test: skipped (python does not run with the ASan runtime preloaded)")
    return()
  endif()
  list(APPEND _py_env ${_asan_env})
elseif(TETMESH_SANITIZERS MATCHES "thread")
  # A TSan runtime must be loaded at startup too and python is not built for it: skip.
  message(STATUS "python binding test: skipped (TETMESH_SANITIZERS=${TETMESH_SANITIZERS})")
  return()
endif()

# -p no:cacheprovider: pytest must not write .pytest_cache into the source tree.
add_test(NAME python_binding
         COMMAND ${TETMESH_PYTHON} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/python/tests)
set_tests_properties(python_binding PROPERTIES ENVIRONMENT "${_py_env}" TIMEOUT 300)
