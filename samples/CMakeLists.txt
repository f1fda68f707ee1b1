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
