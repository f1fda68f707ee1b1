# A host project of the installed SDK, as a user writes one.
cmake_minimum_required(VERSION 3.16)
project(lfd_consumer C)
find_package(lfd 1.2 REQUIRED COMPONENTS mujoco)
add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE lfd::lfd lfd::mujoco)
add_executable(runtime_consumer runtime_consumer.c)
target_link_libraries(runtime_consumer PRIVATE lfd::runtime)
