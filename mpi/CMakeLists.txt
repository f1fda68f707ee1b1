# liblfd_mpi.so: lfd_collective over MPI_COMM_WORLD (include/lfd/lfd_mpi.h),
# built only when an MPI C library is found (Debian: libopenmpi-dev). liblfd
# never links MPI; this library links liblfd (for lfd_set_error) and MPI.
# LFD_MPI_FOUND and LFD_MPIEXEC tell tests/ whether the scale-out tests can run.
find_package(MPI COMPONENTS C QUIET)
if(NOT MPI_C_FOUND)
  message(STATUS "lfd: no MPI found; liblfd_mpi is not built (scripts/bootstrap.sh installs "
                 "libopenmpi-dev openmpi-bin)")
  set(LFD_MPI_FOUND OFF PARENT_SCOPE)
  return()
endif()
set(LFD_MPI_FOUND ON PARENT_SCOPE)
set(LFD_MPIEXEC "${MPIEXEC_EXECUTABLE}" PARENT_SCOPE)

add_library(lfd_mpi SHARED lfd_mpi.cc)
target_link_libraries(lfd_mpi PRIVATE lfd MPI::MPI_C)
target_compile_options(lfd_mpi PRIVATE ${LFD_WARNINGS})
# The C API of MPI only (its deprecated C++ bindings would need libmpi_cxx).
target_compile_definitions(lfd_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
set_target_properties(lfd_mpi PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  BUILD_RPATH "${CMAKE_BINARY_DIR}/lib" INSTALL_RPATH "$ORIGIN"
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/liblfd_mpi.map)
target_link_options(lfd_mpi PRIVATE -Wl,--no-undefined
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/liblfd_mpi.map)
install(TARGETS lfd_mpi)
