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
