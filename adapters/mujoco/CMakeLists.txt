# liblfd_mujoco: the MuJoCo 2.2 adapter. lfd_mujoco_impl holds every source
# (the tests and benchmarks link it to reach internal classes); liblfd_mujoco.so
# is that library behind the adapter version script.

# The task models, embedded at build time: every models/*.xml becomes a byte
# array with its file name in a generated source, so tasks need no files at
# run time. CONFIGURE_DEPENDS: a new model is picked up by the next build.
file(GLOB LFD_MUJOCO_MODELS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/models/*.xml)
set(LFD_MUJOCO_EMBED_CC ${CMAKE_CURRENT_BINARY_DIR}/embedded_models_data.cc)
add_custom_command(
  OUTPUT ${LFD_MUJOCO_EMBED_CC}
  COMMAND ${CMAKE_COMMAND} -DOUT=${LFD_MUJOCO_EMBED_CC} "-DFILES=${LFD_MUJOCO_MODELS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_models.cmake
  DEPENDS ${LFD_MUJOCO_MODELS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_models.cmake
  COMMENT "Embedding ${CMAKE_CURRENT_SOURCE_DIR}/models/*.xml"
  VERBATIM)

file(GLOB LFD_MUJOCO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(lfd_mujoco_impl STATIC ${LFD_MUJOCO_SOURCES} ${LFD_MUJOCO_EMBED_CC})
target_include_directories(lfd_mujoco_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lfd_mujoco_impl PUBLIC lfd_adapter_common mujoco::mujoco)
target_compile_options(lfd_mujoco_impl PRIVATE ${LFD_WARNINGS})
set_target_properties(lfd_mujoco_impl PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

lfd_adapter_library(mujoco IMPL lfd_mujoco_impl)
