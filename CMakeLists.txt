cmake_minimum_required(VERSION 3.25)
project(lfd VERSION 1.2.0 LANGUAGES C CXX)

# Keep in step with LFD_VERSION_* in include/lfd/lfd.h (a test checks).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)

option(LFD_BUILD_TESTS "Build the GoogleTest suites and ABI tests" ON)
option(LFD_BUILD_BENCH "Build the benchmarks" ON)
option(LFD_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(LFD_BUILD_ADAPTERS "Build the MuJoCo and Bullet adapters when found" ON)
option(LFD_REQUIRE_ADAPTERS "Fail to configure when MuJoCo or Bullet is missing" OFF)
option(LFD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LFD_TSAN "Build with ThreadSanitizer (the tsan preset, scripts/tsan.sh)" OFF)
option(LFD_NATIVE "Tune for this machine's CPU (-march=native)" OFF)
if(LFD_BUILD_FUZZ)
  # The libFuzzer targets (tests/fuzz) link the lfd_* static libraries, which
  # need coverage instrumentation and the same sanitizers.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LFD_BUILD_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(FlatBuffers REQUIRED CONFIG)
find_program(LFD_FLATC flatc REQUIRED)

set(LFD_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # Eigen 3.4 trips these on GCC 12 in release builds.
  list(APPEND LFD_WARNINGS -Wno-maybe-uninitialized -Wno-array-bounds -Wno-stringop-overflow)
endif()

# No path of the checkout or the build tree in any binary (debug info, __FILE__):
# an installed, moved lfd carries none (tests/install checks). The build tree's
# own map comes last, so it wins for files under it.
add_compile_options(-ffile-prefix-map=${CMAKE_SOURCE_DIR}/= -ffile-prefix-map=${CMAKE_BINARY_DIR}/=)

if(LFD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(LFD_TSAN)
  # ThreadSanitizer cannot share a process with ASan, nor with the fuzz build's.
  if(LFD_SANITIZE OR LFD_BUILD_FUZZ)
    message(FATAL_ERROR "LFD_TSAN excludes LFD_SANITIZE and LFD_BUILD_FUZZ")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(LFD_NATIVE)
  add_compile_options(-march=native)
endif()

# ---- Schemas: generated at build time with the system flatc, never committed.
set(LFD_GEN_DIR ${CMAKE_BINARY_DIR}/generated)
set(LFD_SCHEMA_HEADERS)
# policy.fbs includes dataset.fbs and checkpoint.fbs both: any change regenerates all.
set(LFD_SCHEMAS ${CMAKE_SOURCE_DIR}/schemas/dataset.fbs ${CMAKE_SOURCE_DIR}/schemas/policy.fbs
                ${CMAKE_SOURCE_DIR}/schemas/checkpoint.fbs)
foreach(schema dataset policy checkpoint)
  set(out ${LFD_GEN_DIR}/schemas/${schema}_generated.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${LFD_FLATC} --cpp --scoped-enums -o ${LFD_GEN_DIR}/schemas
            -I ${CMAKE_SOURCE_DIR}/schemas ${CMAKE_SOURCE_DIR}/schemas/${schema}.fbs
    DEPENDS ${LFD_SCHEMAS}
    COMMENT "flatc ${schema}.fbs")
  list(APPEND LFD_SCHEMA_HEADERS ${out})
endforeach()
add_custom_target(lfd_schemas DEPENDS ${LFD_SCHEMA_HEADERS})

# ---- The core, one static library per folder of sdk/, linked along the
# dependency direction of docs/ARCHITECTURE.md (a folder may use only those
# below it). All are position-independent and hidden; liblfd.so exports only
# the C ABI.
function(lfd_area name)
  cmake_parse_arguments(A "" "" "DIRS;DEPS" ${ARGN})
  set(srcs)
  foreach(d ${A_DIRS})
    file(GLOB s CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${d}/*.cc)
    list(APPEND srcs ${s})
  endforeach()
  if(NOT srcs)
    set(srcs ${CMAKE_SOURCE_DIR}/sdk/core/empty_area.cc)
  endif()
  add_library(${name} STATIC ${srcs})
  add_dependencies(${name} lfd_schemas)
  target_include_directories(${name} PUBLIC
    ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/sdk ${LFD_GEN_DIR})
  target_link_libraries(${name} PUBLIC ${A_DEPS})
  # EIGEN_MAX_ALIGN_BYTES=64: every Eigen-owned buffer starts on a 64-byte
  # boundary in every translation unit, so the AVX2/AVX-512 kernels of sdk/nn
  # see the same alignment whatever the heap addresses are, and results are
  # bit-identical run to run (their loops peel to alignment).
  target_compile_definitions(${name} PUBLIC LFD_BUILDING_LIBRARY EIGEN_MAX_ALIGN_BYTES=64
    $<$<NOT:$<CONFIG:Debug>>:EIGEN_NO_DEBUG>)
  # One section per function and object, so that each shared library keeps
  # only what its exports reach (--gc-sections): liblfd_runtime.so links the
  # same static libraries and keeps the policy runtime alone.
  target_compile_options(${name} PRIVATE ${LFD_WARNINGS} -ffunction-sections -fdata-sections)
  set_target_properties(${name} PROPERTIES
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endfunction()

find_package(Threads REQUIRED)
lfd_area(lfd_core DIRS sdk/core DEPS Eigen3::Eigen Threads::Threads)
lfd_area(lfd_nn DIRS sdk/nn DEPS lfd_core)
lfd_area(lfd_data DIRS sdk/data DEPS lfd_nn)
lfd_area(lfd_env DIRS sdk/env DEPS lfd_core ${CMAKE_DL_LIBS})
lfd_area(lfd_policy DIRS sdk/policy DEPS lfd_data)
lfd_area(lfd_rl DIRS sdk/rl DEPS lfd_policy lfd_env)
lfd_area(lfd_eval DIRS sdk/eval DEPS lfd_policy lfd_env)
lfd_area(lfd_learners DIRS sdk/learners sdk/learners/bc sdk/learners/ppo sdk/learners/trpo sdk/learners/vins sdk/learners/vins_rl sdk/learners/sprinql sdk/learners/dwbc sdk/learners/demodice sdk/learners/irpo sdk/learners/softguide DEPS lfd_rl lfd_eval)

# ---- liblfd.so: the C ABI.
file(GLOB LFD_CAPI_SOURCES CONFIGURE_DEPENDS sdk/capi/*.cc)
add_library(lfd SHARED ${LFD_CAPI_SOURCES})
target_include_directories(lfd
  PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_SOURCE_DIR}/sdk ${LFD_GEN_DIR})
target_link_libraries(lfd PRIVATE lfd_learners)
target_compile_options(lfd PRIVATE ${LFD_WARNINGS})
set_target_properties(lfd PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  LINK_DEPENDS ${CMAKE_SOURCE_DIR}/sdk/capi/liblfd.map)
add_dependencies(lfd lfd_schemas)
target_link_options(lfd PRIVATE
  -Wl,--version-script=${CMAKE_SOURCE_DIR}/sdk/capi/liblfd.map -Wl,--no-undefined
  -Wl,-z,defs -Wl,--gc-sections)

# ---- liblfd_runtime.so: the policy calls only (lfd.h, "The policy runtime"),
# for hosts that run policies and nothing else: sdk/policy and what it needs,
# no learners, datasets or envs.
set(LFD_RUNTIME_SOURCES sdk/capi/api_policy.cc sdk/capi/api_errors.cc sdk/capi/version.cc
  sdk/capi/boundary.cc sdk/capi/handle_registry.cc)
add_library(lfd_runtime SHARED ${LFD_RUNTIME_SOURCES})
target_include_directories(lfd_runtime
  PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_SOURCE_DIR}/sdk ${LFD_GEN_DIR})
target_link_libraries(lfd_runtime PRIVATE lfd_policy)
target_compile_options(lfd_runtime PRIVATE ${LFD_WARNINGS} -ffunction-sections -fdata-sections)
set_target_properties(lfd_runtime PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  LINK_DEPENDS ${CMAKE_SOURCE_DIR}/sdk/capi/liblfd_runtime.map)
add_dependencies(lfd_runtime lfd_schemas)
target_link_options(lfd_runtime PRIVATE
  -Wl,--version-script=${CMAKE_SOURCE_DIR}/sdk/capi/liblfd_runtime.map -Wl,--no-undefined
  -Wl,-z,defs -Wl,--gc-sections)

# ---- The lfd command-line tool: a host like any other (public header only).
file(GLOB LFD_CLI_SOURCES CONFIGURE_DEPENDS sdk/cli/*.cc)
add_executable(lfd_cli ${LFD_CLI_SOURCES})
set_target_properties(lfd_cli PROPERTIES OUTPUT_NAME lfd
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  BUILD_RPATH "${CMAKE_BINARY_DIR}/lib" INSTALL_RPATH "$ORIGIN/../lib")
# zlib: the deflate stream and CRC-32 of the PNG frames `lfd eval --frames` writes.
find_package(ZLIB REQUIRED)
# dl: `lfd train --mpi` dlopens liblfd_mpi.so.1, so the CLI runs where it is absent.
target_link_libraries(lfd_cli PRIVATE lfd ZLIB::ZLIB ${CMAKE_DL_LIBS})
target_compile_options(lfd_cli PRIVATE ${LFD_WARNINGS})
# Committed expert snapshots (experts/): the CLI looks in ../share/lfd/experts
# beside its own executable, in an install and in the build tree alike (here
# a link to the checkout's experts/), so no path is compiled in.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/lfd)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/experts ${CMAKE_BINARY_DIR}/share/lfd/experts SYMBOLIC)

if(LFD_BUILD_ADAPTERS AND EXISTS ${CMAKE_SOURCE_DIR}/adapters/CMakeLists.txt)
  add_subdirectory(adapters)
endif()
# Dataset formats (liblfd_interop): also in the fuzz build, which fuzzes them.
add_subdirectory(interop)
# Scale-out over MPI (liblfd_mpi, docs/scaleout.md): only when an MPI is found.
option(LFD_BUILD_MPI "Build liblfd_mpi when an MPI is found" ON)
set(LFD_MPI_FOUND OFF)
if(LFD_BUILD_MPI)
  add_subdirectory(mpi)
endif()
add_subdirectory(samples)
if(LFD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LFD_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---- Install: libraries, CLI, headers, experts, and the CMake package and
# pkg-config files, all relocatable (paths relative to where they are).
target_include_directories(lfd PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(lfd_runtime PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(lfd_runtime PROPERTIES EXPORT_NAME runtime)
install(TARGETS lfd lfd_runtime EXPORT lfdTargets)
install(TARGETS lfd_cli)
set(LFD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lfd)
install(EXPORT lfdTargets NAMESPACE lfd:: DESTINATION ${LFD_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/lfdConfig.cmake.in ${CMAKE_BINARY_DIR}/lfdConfig.cmake
  INSTALL_DESTINATION ${LFD_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/lfdConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/lfdConfig.cmake ${CMAKE_BINARY_DIR}/lfdConfigVersion.cmake
  DESTINATION ${LFD_CMAKE_DIR})
file(RELATIVE_PATH LFD_PC_UP "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
configure_file(cmake/lfd.pc.in ${CMAKE_BINARY_DIR}/lfd.pc @ONLY)
configure_file(cmake/lfd-runtime.pc.in ${CMAKE_BINARY_DIR}/lfd-runtime.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/lfd.pc ${CMAKE_BINARY_DIR}/lfd-runtime.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(DIRECTORY experts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lfd/experts
  FILES_MATCHING PATTERN "*.lfdp")
install(DIRECTORY include/lfd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
