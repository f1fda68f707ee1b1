# liblfd_interop.so: dataset import and export in other ecosystems' formats
# (Minari, D4RL, robomimic HDF5, NPZ, CSV), built beside liblfd.so where
# lfd_dataset_import finds it. Public API only, plus libhdf5 and zlib.
find_package(HDF5 COMPONENTS C)
find_package(ZLIB)
find_package(nlohmann_json 3 QUIET CONFIG)
if(NOT HDF5_FOUND OR NOT ZLIB_FOUND OR NOT nlohmann_json_FOUND)
  if(LFD_REQUIRE_ADAPTERS)
    message(FATAL_ERROR "lfd: liblfd_interop needs libhdf5-dev, zlib1g-dev and "
                        "nlohmann-json3-dev (scripts/bootstrap.sh installs them)")
  endif()
  message(STATUS "lfd: HDF5, zlib or nlohmann-json not found; liblfd_interop is not built")
  return()
endif()

file(GLOB LFD_INTEROP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER LFD_INTEROP_SOURCES EXCLUDE REGEX "(entry|bridge)\\.cc$")
# The formats as a static library that needs no liblfd (only lfd.h's types:
# the fuzz targets link it), and the shared library around it -- the bridge to
# lfd_dataset and the entry -- exporting only lfd_interop_entry.
add_library(lfd_interop_impl STATIC ${LFD_INTEROP_SOURCES})
target_include_directories(lfd_interop_impl PUBLIC ${CMAKE_SOURCE_DIR}/include
                           ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(lfd_interop_impl PUBLIC ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
target_link_libraries(lfd_interop_impl PUBLIC ${HDF5_C_LIBRARIES} ZLIB::ZLIB
                      nlohmann_json::nlohmann_json)
target_compile_options(lfd_interop_impl PRIVATE ${LFD_WARNINGS})
set_target_properties(lfd_interop_impl PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

add_library(lfd_interop SHARED entry.cc bridge.cc)
target_link_libraries(lfd_interop PRIVATE lfd_interop_impl lfd)
target_compile_options(lfd_interop PRIVATE ${LFD_WARNINGS})
set_target_properties(lfd_interop PROPERTIES
  OUTPUT_NAME lfd_interop
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  BUILD_RPATH "${CMAKE_BINARY_DIR}/lib" INSTALL_RPATH "$ORIGIN")
target_link_options(lfd_interop PRIVATE -Wl,--no-undefined
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/liblfd_interop.map)
install(TARGETS lfd_interop)
