# Sample hosts are built here and run by tests/abi (see tests/abi/CMakeLists.txt).
if(TARGET lfd_mujoco)
  find_package(mujoco 2.2 QUIET CONFIG)  # imported targets are per directory
endif()
file(GLOB LFD_SAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
foreach(src ${LFD_SAMPLES})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^mujoco_" AND NOT TARGET lfd_mujoco)
    continue()
  endif()
  add_executable(sample_${name} ${src})
  set_target_properties(sample_${name} PROPERTIES OUTPUT_NAME ${name}
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
    BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")
  target_compile_options(sample_${name} PRIVATE -Wall -Wextra -Werror -pedantic)
  # Strict C99 (-std=c99, not gnu99): what a host author copying the file compiles with.
  set_target_properties(sample_${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
    C_EXTENSIONS OFF)
  if(name STREQUAL "dlopen_host")
    # Resolves only lfd_get_api at run time: header only, no link to liblfd.
    target_include_directories(sample_${name} PRIVATE ${CMAKE_SOURCE_DIR}/include)
    target_link_libraries(sample_${name} PRIVATE ${CMAKE_DL_LIBS} m)
    add_dependencies(sample_${name} lfd)
  elseif(name MATCHES "^mujoco_")
    # A MuJoCo host: links MuJoCo, liblfd_mujoco (attach, recorder) and liblfd.
    target_link_libraries(sample_${name} PRIVATE lfd_mujoco lfd mujoco::mujoco m)
  else()
    target_link_libraries(sample_${name} PRIVATE lfd m)
  endif()
endforeach()

# The Bullet host (C++: Bullet is a C++ library): links its own Bullet (the same
# shared libraries liblfd_bullet uses, so the world it passes is the adapter's kind),
# liblfd_bullet (attach, recorder) and liblfd.
if(TARGET lfd_bullet)
  find_package(Bullet QUIET CONFIG)
  add_executable(sample_bullet_host ${CMAKE_CURRENT_SOURCE_DIR}/bullet_host.cc)
  set_target_properties(sample_bullet_host PROPERTIES OUTPUT_NAME bullet_host
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin BUILD_RPATH "${CMAKE_BINARY_DIR}/lib"
    CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(sample_bullet_host PRIVATE -Wall -Wextra -Werror -pedantic)
  # Bullet's headers are SYSTEM: they do not pass -Wpedantic -Werror.
  target_include_directories(sample_bullet_host SYSTEM PRIVATE
    ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
  target_link_libraries(sample_bullet_host PRIVATE lfd_bullet lfd
    ${LFD_BULLET_BulletDynamics_LIBRARY} ${LFD_BULLET_BulletCollision_LIBRARY}
    ${LFD_BULLET_LinearMath_LIBRARY})
endif()

# The samples that exist since 1.0, built once more from the 1.0 header
# (tests/abi/v1_0/include, frozen) and run by tests/abi against today's library:
# a host built at 1.0 keeps working.
foreach(name dlopen_host record_and_clone)
  set(t sample_${name}_v1_0)
  add_executable(${t} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.c)
  set_target_properties(${t} PROPERTIES OUTPUT_NAME ${name}_v1_0
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin BUILD_RPATH "${CMAKE_BINARY_DIR}/lib"
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(${t} PRIVATE -Wall -Wextra -Werror -pedantic)
  target_include_directories(${t} BEFORE PRIVATE ${CMAKE_SOURCE_DIR}/tests/abi/v1_0/include)
  if(name STREQUAL "dlopen_host")
    target_link_libraries(${t} PRIVATE ${CMAKE_DL_LIBS} m)
    add_dependencies(${t} lfd)
  else()
    target_link_libraries(${t} PRIVATE lfd m)
  endif()
endforeach()
