# liblfd_bullet: the Bullet 3.24 task suite and attach-to-a-host-world env.
#
# Built on Debian's single-precision Bullet (BulletConfig.cmake, btScalar =
# float, libraries without the -float64 suffix): that is what
# find_package(Bullet) and pkg-config bullet give a host by default, and a
# world attached through lfd_bullet_env_attach must have been built with the
# same btScalar as this library, or the class layouts differ. Why float is
# enough for the tasks is in docs/envs/bullet.md.
if(BULLET_DEFINITIONS MATCHES "BT_USE_DOUBLE_PRECISION")
  message(FATAL_ERROR "lfd: liblfd_bullet is written for Bullet's float build "
                      "(BulletConfig.cmake); found the float64 one")
endif()

# The config file gives paths relative to BULLET_ROOT_DIR and bare library
# names; resolve them to full paths so nothing depends on link_directories.
set(LFD_BULLET_LIBS)
foreach(lib BulletDynamics BulletCollision LinearMath)
  find_library(LFD_BULLET_${lib}_LIBRARY NAMES ${lib}
               HINTS ${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS} NO_DEFAULT_PATH)
  if(NOT LFD_BULLET_${lib}_LIBRARY)
    find_library(LFD_BULLET_${lib}_LIBRARY NAMES ${lib} REQUIRED)
  endif()
  list(APPEND LFD_BULLET_LIBS ${LFD_BULLET_${lib}_LIBRARY})
endforeach()

file(GLOB LFD_BULLET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(lfd_bullet_impl STATIC ${LFD_BULLET_SOURCES})
target_include_directories(lfd_bullet_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Bullet's headers are SYSTEM: they do not pass -Wpedantic -Werror.
target_include_directories(lfd_bullet_impl SYSTEM PUBLIC
  ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
target_link_libraries(lfd_bullet_impl PUBLIC lfd_adapter_common ${LFD_BULLET_LIBS})
target_compile_options(lfd_bullet_impl PRIVATE ${LFD_WARNINGS})
set_target_properties(lfd_bullet_impl PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

lfd_adapter_library(bullet IMPL lfd_bullet_impl)
