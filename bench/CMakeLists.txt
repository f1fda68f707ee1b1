# Benchmarks. bench/capi_*.cc measure through liblfd.so (the C ABI);
# bench/mujoco_*.cc and bench/bullet_*.cc link an adapter's implementation
# library (and are skipped when that adapter is not built); other bench/*.cc
# link the internal libraries directly.
find_package(benchmark QUIET)
file(GLOB LFD_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src ${LFD_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  set(adapter_impl)
  if(name MATCHES "^(mujoco|bullet)_")
    set(adapter_impl lfd_${CMAKE_MATCH_1}_impl)
    if(NOT TARGET ${adapter_impl})
      continue()
    endif()
  endif()
  add_executable(bench_${name} ${src})
  set_target_properties(bench_${name} PROPERTIES OUTPUT_NAME ${name}
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench
    BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")
  if(adapter_impl)
    target_link_libraries(bench_${name} PRIVATE ${adapter_impl} lfd)
  elseif(name MATCHES "^capi_")
    target_link_libraries(bench_${name} PRIVATE lfd)
  else()
    target_link_libraries(bench_${name} PRIVATE lfd_learners)
  endif()
  if(benchmark_FOUND)
    target_link_libraries(bench_${name} PRIVATE benchmark::benchmark)
  endif()
endforeach()

# Smoke runs of the results-table drivers (DESIGN §5: a tiny budget of each,
# so that a driver and its report cannot rot): the targets as built
# (SKIP_BUILD=1), raw results, table and scratch in a fresh folder of the
# build tree. The table's numbers mean nothing at these budgets.
if(LFD_BUILD_TESTS AND TARGET lfd_mujoco)
  set(smoke ${CMAKE_BINARY_DIR}/bench_smoke)
  set(drivers
    "irpo|run_irpo_bench.sh|STEPS=4096 TASKS_MAIN=reach SEEDS_MAIN=0 SEEDS_OTHER=0 PARTS=main"
    "sprinql|run_sprinql_bench.sh|STEPS=200 REWARD_STEPS=50 TASKS_N3=reach SEEDS_MAIN=0 SEEDS_OTHER=0 PARTS=n3"
    "softguide|run_softguide_bench.sh|STEPS=4096 STEPS_CAR=4096 TASKS_MAIN=car SEEDS_MAIN=0 SEEDS_OTHER=0 PARTS=main")
  foreach(entry ${drivers})
    string(REPLACE "|" ";" parts "${entry}")
    list(GET parts 0 name)
    list(GET parts 1 script)
    list(GET parts 2 vars)
    set(dir ${smoke}/${name})
    add_test(NAME bench_smoke.${name}
      COMMAND sh -c "rm -rf '${dir}' && env SKIP_BUILD=1 JOBS=2 ${vars} RAW='${dir}/raw' OUT='${dir}/table.md' WORK='${dir}/work' '${CMAKE_SOURCE_DIR}/bench/${script}' '${CMAKE_BINARY_DIR}' && test -s '${dir}/table.md'")
    set_tests_properties(bench_smoke.${name} PROPERTIES LABELS bench TIMEOUT 600)
  endforeach()
  # The interchange table's driver (Python; its own flags): 2000 steps, one repeat.
  find_program(LFD_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  add_test(NAME bench_smoke.interop
    COMMAND sh -c "rm -rf '${smoke}/interop' && mkdir -p '${smoke}/interop' && '${LFD_SYSTEM_PYTHON}' '${CMAKE_SOURCE_DIR}/bench/run_interop_bench.py' --build '${CMAKE_BINARY_DIR}' --steps 2000 --repeats 1 --out '${smoke}/interop/table.md' && test -s '${smoke}/interop/table.md'")
  set_tests_properties(bench_smoke.interop PROPERTIES LABELS bench TIMEOUT 600)
endif()
