# Benchmarks. bench/capi_*.cc measure through liblfd.so (the C ABI); other
# bench/*.cc link the internal libraries directly.
find_package(benchmark QUIET)
file(GLOB LFD_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src ${LFD_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  set_target_properties(bench_${name} PROPERTIES OUTPUT_NAME ${name}
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench
    BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")
  if(name MATCHES "^capi_")
    target_link_libraries(bench_${name} PRIVATE lfd)
  else()
    target_link_libraries(bench_${name} PRIVATE lfd_learners)
  endif()
  if(benchmark_FOUND)
    target_link_libraries(bench_${name} PRIVATE benchmark::benchmark)
  endif()
endforeach()
