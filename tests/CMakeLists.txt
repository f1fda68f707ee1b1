find_package(GTest REQUIRED)
include(GoogleTest)

set(LFD_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# ---- The threaded tests: ctest label "threads".
# The tests written to check lfd under threads: threads of their own calling one handle or
# many, a vector env or an online learner with num_threads > 1 (host callbacks then run on
# the pool's workers), a cancel decided on another thread, MuJoCo's process-wide hooks with
# guarded calls on several threads, the policy runtime acting on many threads. The
# ThreadSanitizer phase (scripts/tsan.sh) runs these alone, `ctest -L threads` in any tree.
#   lfd_threads(<binary> <source> <gtest filter>): the tests of <source>, one of
#   lfd_<binary>_tests' sources, that <filter> matches are threads tests.
# In the TSan tree (LFD_TSAN) a binary that holds threads tests is built from the sources
# listed here alone, and the target lfd_threads_tests (below; what the tsan build preset
# builds) builds those binaries: a new threaded test is added here and nowhere else.
# Left out on purpose, to keep the TSan build small: the rl and learners unit tests that
# compare thread counts (RolloutTest.ThreadCountDoesNotChangeTheRollout, the ppo/trpo resume
# tests with num_threads=2) and core's ThreadErrorTest (thread-local messages, no shared
# state), whose binaries would double the build, while capi's Threads.* drive the same
# rollouts (PPO over a pooled vector env) and last-error messages on worker threads through
# the instrumented liblfd; and VecEnvTest.BulletCartpoleOnTwoThreads*, which would add the
# Bullet adapter to the build for code without shared state (the adapters' common glue runs
# instrumented in the MuJoCo one).
macro(lfd_threads binary source filter)
  list(APPEND LFD_THREADS_SOURCES_${binary} ${CMAKE_CURRENT_SOURCE_DIR}/${source})
  list(APPEND LFD_THREADS_FILTER_${binary} "${filter}")
endmacro()
lfd_threads(env unit/env/vec_env_test.cc "ParallelForTest.*")
lfd_threads(capi capi/capi_threads_test.cc "Threads.*")
lfd_threads(capi capi/bad_input_test.cc "Threads.*")
# Replicas of a data-parallel job as threads of one process (tests/mpi/thread_collective.h).
lfd_threads(capi capi/api_collective_test.cc "Collective.*")
lfd_threads(capi capi/capi_vec_env_test.cc
            "VecEnvTest.OneAndTwoThreadsGiveIdenticalTrajectories:VecEnvTest.Mujoco*OnTwoThreads*")
lfd_threads(mujoco mujoco/guard_test.cc "MjGuard.ThreadsCatchTheirOwnErrors:MjGuard.AnUnguarded*")
lfd_threads(mujoco mujoco/mj_env_test.cc "MjEnv.TwoThreadsStepWhileOneFails")

# The sources of lfd_<binary>_tests in this tree: `all`, or in the TSan tree its threaded
# sources when it has any.
function(lfd_test_sources binary all out)
  if(LFD_TSAN AND LFD_THREADS_SOURCES_${binary})
    set(${out} ${LFD_THREADS_SOURCES_${binary}} PARENT_SCOPE)
  else()
    set(${out} ${all} PARENT_SCOPE)
  endif()
endfunction()

# gtest_discover_tests for `target` with `labels`; the tests `threaded` matches (a list of
# gtest filters, may be empty) get the label "threads" too. The labels are set by a script of our
# own that ctest runs after the discovered tests are added: gtest_discover_tests' PROPERTIES
# reach its generated set_tests_properties as loose words, so LABELS "a;b" there gave the
# label a alone and a property named b.
function(lfd_discover_tests target labels threaded)
  list(REMOVE_DUPLICATES threaded)
  string(REPLACE ";" ":" threaded "${threaded}")
  set(script ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
  if(threaded)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120 TEST_FILTER "-${threaded}"
                         TEST_LIST ${target}_plain)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120 TEST_FILTER "${threaded}"
                         TEST_LIST ${target}_threads)
  else()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120 TEST_LIST ${target}_plain)
  endif()
  file(WRITE ${script}
    "foreach(t IN LISTS ${target}_plain)\n"
    "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${labels}\")\n"
    "endforeach()\n"
    "foreach(t IN LISTS ${target}_threads)\n"
    "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${labels};threads\")\n"
    "endforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
endfunction()

# Unit tests of the C++ core: one binary per sdk/ folder, tests/unit/<area>/
# mirroring sdk/<area>/ file for file, linked against that area only.
foreach(area core nn data env policy rl eval learners)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${area}/*_test.cc)
  lfd_test_sources(${area} "${srcs}" srcs)
  if(srcs)
    add_executable(lfd_${area}_tests ${srcs})
    target_link_libraries(lfd_${area}_tests PRIVATE lfd_${area} GTest::gtest_main)
    target_include_directories(lfd_${area}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(lfd_${area}_tests PRIVATE
      LFD_TEST_DATA_DIR="${LFD_TEST_DATA_DIR}" LFD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    target_compile_options(lfd_${area}_tests PRIVATE ${LFD_WARNINGS})
    lfd_discover_tests(lfd_${area}_tests "unit;${area}" "${LFD_THREADS_FILTER_${area}}")
  endif()
endforeach()

# Tests through the public C ABI only (liblfd.so): bad input, files, end to end.
file(GLOB_RECURSE LFD_CAPI_TEST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/capi/*_test.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/files/*_test.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/integration/*_test.cc)
lfd_test_sources(capi "${LFD_CAPI_TEST_SOURCES}" LFD_CAPI_TEST_SOURCES)
if(LFD_CAPI_TEST_SOURCES)
  add_executable(lfd_capi_tests ${LFD_CAPI_TEST_SOURCES})
  target_link_libraries(lfd_capi_tests PRIVATE lfd GTest::gtest_main Threads::Threads)
  target_include_directories(lfd_capi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(lfd_capi_tests PRIVATE
    LFD_TEST_DATA_DIR="${LFD_TEST_DATA_DIR}"
    LFD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
    LFD_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  target_compile_options(lfd_capi_tests PRIVATE ${LFD_WARNINGS})
  set_target_properties(lfd_capi_tests PROPERTIES BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")
  lfd_discover_tests(lfd_capi_tests capi "${LFD_THREADS_FILTER_capi}")

  # Fake adapter libraries for the loader tests (capi/adapter_loader_test.cc), in their
  # own directory, reached through LFD_ADAPTER_PATH.
  set(fake_dir ${CMAKE_CURRENT_BINARY_DIR}/fake_adapters)
  foreach(variant "fakesim;" "noentry;FAKE_NO_ENTRY" "wrongabi;FAKE_WRONG_ABI")
    list(GET variant 0 prefix)
    list(GET variant 1 define)
    add_library(lfd_fake_adapter_${prefix} MODULE capi/fake_adapter.c)
    target_include_directories(lfd_fake_adapter_${prefix} PRIVATE ${CMAKE_SOURCE_DIR}/include)
    target_compile_definitions(lfd_fake_adapter_${prefix} PRIVATE FAKE_PREFIX="${prefix}" ${define})
    target_link_libraries(lfd_fake_adapter_${prefix} PRIVATE lfd)
    set_target_properties(lfd_fake_adapter_${prefix} PROPERTIES
      PREFIX "" OUTPUT_NAME liblfd_${prefix} SUFFIX ".so"
      LIBRARY_OUTPUT_DIRECTORY ${fake_dir} C_VISIBILITY_PRESET hidden)
    add_dependencies(lfd_capi_tests lfd_fake_adapter_${prefix})
  endforeach()
  target_compile_definitions(lfd_capi_tests PRIVATE LFD_FAKE_ADAPTER_DIR="${fake_dir}")
endif()

# Allocation-failure injection through the C ABI: its own binary, because it
# replaces the global operator new (tests/oom/oom_injection_test.cc).
add_executable(lfd_oom_tests ${CMAKE_CURRENT_SOURCE_DIR}/oom/oom_injection_test.cc)
target_link_libraries(lfd_oom_tests PRIVATE lfd GTest::gtest_main Threads::Threads)
target_compile_options(lfd_oom_tests PRIVATE ${LFD_WARNINGS})
set_target_properties(lfd_oom_tests PROPERTIES BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")
gtest_discover_tests(lfd_oom_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS capi)

# Adapter tests: tests/<adapter>/*_test.cc link the adapter's implementation
# library (internal classes) and liblfd.so; liblfd finds liblfd_<adapter>.so
# beside itself in build/lib for the tests that go through lfd_env_create.
foreach(adapter mujoco bullet)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${adapter}/*_test.cc)
  lfd_test_sources(${adapter} "${srcs}" srcs)
  if(srcs AND TARGET lfd_${adapter}_impl)
    add_executable(lfd_${adapter}_tests ${srcs})
    target_link_libraries(lfd_${adapter}_tests PRIVATE lfd_${adapter}_impl lfd GTest::gtest_main
                          Threads::Threads)
    add_dependencies(lfd_${adapter}_tests lfd_${adapter})
    target_include_directories(lfd_${adapter}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(lfd_${adapter}_tests PRIVATE
      LFD_TEST_DATA_DIR="${LFD_TEST_DATA_DIR}" LFD_LIB_DIR="${CMAKE_BINARY_DIR}/lib")
    target_compile_options(lfd_${adapter}_tests PRIVATE ${LFD_WARNINGS})
    set_target_properties(lfd_${adapter}_tests PROPERTIES BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")
    lfd_discover_tests(lfd_${adapter}_tests "adapter;${adapter}" "${LFD_THREADS_FILTER_${adapter}}")
  endif()
endforeach()

add_subdirectory(python)

# The layout rules (unique basenames, include layering, namespaces, include
# guards; docs/ARCHITECTURE.md), and a self-test that each rule fires.
find_program(LFD_LAYOUT_PYTHON python3 HINTS /usr/bin REQUIRED)
add_test(NAME layout.rules
  COMMAND ${LFD_LAYOUT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.py ${CMAKE_SOURCE_DIR})
add_test(NAME layout.rules_self_test
  COMMAND ${LFD_LAYOUT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.py --self-test)
set_tests_properties(layout.rules layout.rules_self_test PROPERTIES LABELS layout)

# The installed package, moved: find_package and pkg-config consumers build and
# run, no build or checkout path is compiled into an installed binary, the CLI
# finds its experts (tests/install). Not in sanitized builds, whose libraries
# need the sanitizer runtimes in every consumer.
if(NOT LFD_SANITIZE)
  find_program(LFD_PKG_CONFIG pkg-config REQUIRED)
  add_test(NAME install.relocated_package
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/relocated_install_test.sh
            ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(install.relocated_package PROPERTIES LABELS install TIMEOUT 300)
  # The Python wheel (scripts/build_wheel.sh from this tree) in a new venv.
  add_test(NAME install.python_wheel
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/wheel_test.sh ${CMAKE_SOURCE_DIR}
            ${CMAKE_BINARY_DIR})
  set_tests_properties(install.python_wheel PROPERTIES LABELS install TIMEOUT 300
    RESOURCE_LOCK lfd_install)
  set_tests_properties(install.relocated_package PROPERTIES RESOURCE_LOCK lfd_install)
endif()

# Scale-out under mpirun (tests/mpi). Not in sanitized builds: Open MPI's
# own allocations would be reported as leaks; the same protocol runs there
# through lfd_capi_tests' thread collective (capi/api_collective_test.cc).
if(NOT LFD_SANITIZE)
  add_subdirectory(mpi)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/abi/CMakeLists.txt)
  add_subdirectory(abi)
endif()
if(LFD_BUILD_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()

# Every binary that holds a "threads" test (above; and abi.runtime_acts_as_liblfd): what the
# tsan build preset builds, so that scripts/tsan.sh runs every threads test there is.
add_custom_target(lfd_threads_tests)
foreach(binary core nn data env policy rl eval learners capi mujoco bullet)
  if(LFD_THREADS_SOURCES_${binary} AND TARGET lfd_${binary}_tests)
    add_dependencies(lfd_threads_tests lfd_${binary}_tests)
  endif()
endforeach()
if(TARGET abi_runtime_test)
  add_dependencies(lfd_threads_tests abi_runtime_test)
endif()
# VecEnvTest.MujocoHopperOnTwoThreads* loads the MuJoCo adapter through liblfd.
if(TARGET lfd_mujoco)
  add_dependencies(lfd_threads_tests lfd_mujoco)
endif()
