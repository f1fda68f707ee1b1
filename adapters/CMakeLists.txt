# Adapter libraries: liblfd_<prefix>.so, built beside liblfd.so (build/lib),
# where lfd_env_create finds them. They use only the public headers and
# liblfd's exported calls, plus their simulator.

# Shared adapter machinery (options, errors, the AdapterEnv -> callbacks glue,
# the lfd_adapter table). Public API only.
file(GLOB LFD_ADAPTER_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cc)
add_library(lfd_adapter_common STATIC ${LFD_ADAPTER_COMMON_SOURCES})
target_include_directories(lfd_adapter_common PUBLIC
  ${CMAKE_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(lfd_adapter_common PUBLIC lfd)
target_compile_options(lfd_adapter_common PRIVATE ${LFD_WARNINGS})
set_target_properties(lfd_adapter_common PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# lfd_adapter_library(<prefix> IMPL <static target>): the shared library
# liblfd_<prefix>.so made of the adapter's static implementation library,
# exporting only lfd_adapter_entry and lfd_<prefix>_* (adapters/adapter.map.in).
function(lfd_adapter_library prefix)
  cmake_parse_arguments(A "" "IMPL" "" ${ARGN})
  set(map ${CMAKE_CURRENT_BINARY_DIR}/liblfd_${prefix}.map)
  configure_file(${CMAKE_SOURCE_DIR}/adapters/adapter.map.in ${map} @ONLY)
  add_library(lfd_${prefix} SHARED ${CMAKE_SOURCE_DIR}/adapters/common/empty_unit.c)
  # Whole archive: the exported calls are referenced by nothing inside.
  target_link_libraries(lfd_${prefix} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${A_IMPL}>")
  set_target_properties(lfd_${prefix} PROPERTIES
    OUTPUT_NAME lfd_${prefix}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
    BUILD_RPATH "${CMAKE_BINARY_DIR}/lib" INSTALL_RPATH "$ORIGIN"
    LINK_DEPENDS ${map})
  target_link_options(lfd_${prefix} PRIVATE -Wl,--version-script=${map} -Wl,--no-undefined)
  # lfd::<prefix> of the CMake package (component <prefix>): its header is
  # lfd/lfd_<prefix>.h, its calls need liblfd.
  target_include_directories(lfd_${prefix} INTERFACE
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(lfd_${prefix} INTERFACE lfd)
  set_target_properties(lfd_${prefix} PROPERTIES EXPORT_NAME ${prefix})
  install(TARGETS lfd_${prefix} EXPORT lfd_${prefix}Targets)
  install(EXPORT lfd_${prefix}Targets NAMESPACE lfd:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lfd)
endfunction()

find_package(mujoco 2.2 QUIET CONFIG)
if(mujoco_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/CMakeLists.txt)
  add_subdirectory(mujoco)
elseif(LFD_REQUIRE_ADAPTERS)
  message(FATAL_ERROR "lfd: MuJoCo 2.2 not found (apt-get install libmujoco-dev libqhull-dev, "
                      "or scripts/bootstrap.sh)")
else()
  message(STATUS "lfd: MuJoCo not found; liblfd_mujoco is not built")
endif()

find_package(Bullet QUIET CONFIG)
if(BULLET_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bullet/CMakeLists.txt)
  add_subdirectory(bullet)
elseif(LFD_REQUIRE_ADAPTERS)
  message(FATAL_ERROR "lfd: Bullet not found (apt-get install libbullet-dev, or "
                      "scripts/bootstrap.sh)")
else()
  message(STATUS "lfd: Bullet not found; liblfd_bullet is not built")
endif()
