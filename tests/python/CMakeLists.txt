# Python tests: the ctypes binding (bindings/python) and the `lfd` CLI run as
# a subprocess. Plain unittest on Debian's python3 (numpy optional), one
# ctest per module so they run in parallel and time out separately.
if(EXISTS /usr/bin/python3)
  set(LFD_PYTHON /usr/bin/python3 CACHE FILEPATH "Python used by the Python tests")
else()
  find_package(Python3 COMPONENTS Interpreter)
  set(LFD_PYTHON ${Python3_EXECUTABLE} CACHE FILEPATH "Python used by the Python tests")
endif()

set(LFD_PYTHON_ENV "LFD_LIBRARY=$<TARGET_FILE:lfd>;LFD_CLI=$<TARGET_FILE:lfd_cli>;PYTHONDONTWRITEBYTECODE=1")
set(LFD_PYTHON_TIMEOUT 180)
if(LFD_SANITIZE)
  # A sanitized Debug build runs the CLI several times slower: every subprocess
  # timeout in the tests (tests/python/_common.py) and ctest's own grow with it.
  list(APPEND LFD_PYTHON_ENV "LFD_TEST_TIMEOUT_SCALE=5" "LFD_TEST_SANITIZED=1")
  set(LFD_PYTHON_TIMEOUT 900)
  # python3 is not instrumented: the sanitizer runtimes must be loaded first,
  # and Python's own allocations at exit are not lfd's leaks.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE asan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
                  OUTPUT_VARIABLE ubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND LFD_PYTHON_ENV "LD_PRELOAD=${asan}:${ubsan}" "ASAN_OPTIONS=detect_leaks=0")
endif()

if(LFD_PYTHON)
  file(GLOB LFD_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
  foreach(test ${LFD_PYTHON_TESTS})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python_${name}
             COMMAND ${LFD_PYTHON} -m unittest -v ${name}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(python_${name} PROPERTIES
      ENVIRONMENT "${LFD_PYTHON_ENV}"
      LABELS "python"
      TIMEOUT ${LFD_PYTHON_TIMEOUT})
  endforeach()
endif()
