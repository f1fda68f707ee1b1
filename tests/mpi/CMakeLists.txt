# Scale-out tests under mpirun (docs/scaleout.md): mpi_host.cc's jobs and
# `lfd train --mpi`, each as `mpirun -np 2 --oversubscribe` through
# run_mpi.sh, which bounds the time so that a hang fails. Without MPI the
# tests are still registered as one failing test: a missing dependency fails,
# it does not skip. (The thread-collective tests of the same jobs are in
# lfd_capi_tests, api_collective_test.cc, and run in every build.)
set(run_mpi ${CMAKE_CURRENT_SOURCE_DIR}/run_mpi.sh)
if(NOT LFD_MPI_FOUND)
  add_test(NAME mpi.available COMMAND sh -c
    "echo 'no MPI was found when configuring: install libopenmpi-dev openmpi-bin (scripts/bootstrap.sh) and reconfigure'; exit 1")
  set_tests_properties(mpi.available PROPERTIES LABELS mpi)
  return()
endif()

add_executable(lfd_mpi_host mpi_host.cc)
target_link_libraries(lfd_mpi_host PRIVATE lfd lfd_mpi Threads::Threads)
target_include_directories(lfd_mpi_host PRIVATE ${CMAKE_SOURCE_DIR}/include)
target_compile_options(lfd_mpi_host PRIVATE ${LFD_WARNINGS})
set_target_properties(lfd_mpi_host PROPERTIES BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")

set(host $<TARGET_FILE:lfd_mpi_host>)
add_test(NAME mpi.ppo_replicas_identical COMMAND ${run_mpi} ${LFD_MPIEXEC} 2 ok 120 ${host} identical ppo)
add_test(NAME mpi.trpo_replicas_identical COMMAND ${run_mpi} ${LFD_MPIEXEC} 2 ok 120 ${host} identical trpo)
add_test(NAME mpi.bc_replicas_identical COMMAND ${run_mpi} ${LFD_MPIEXEC} 2 ok 120 ${host} identical bc)
add_test(NAME mpi.failing_rank_stops_all COMMAND ${run_mpi} ${LFD_MPIEXEC} 2 ok 120 ${host} fail)
add_test(NAME mpi.killed_rank_ends_job COMMAND ${run_mpi} ${LFD_MPIEXEC} 2 fails 60 ${host} kill)
add_test(NAME mpi.ppo_resume_bit_exact COMMAND ${run_mpi} ${LFD_MPIEXEC} 2 ok 120 ${host} resume ppo)
add_test(NAME mpi.trpo_resume_bit_exact COMMAND ${run_mpi} ${LFD_MPIEXEC} 2 ok 120 ${host} resume trpo)
add_test(NAME mpi.bc_resume_bit_exact COMMAND ${run_mpi} ${LFD_MPIEXEC} 2 ok 120 ${host} resume bc)
add_test(NAME mpi.cli_train COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_mpi_test.sh ${run_mpi}
  ${LFD_MPIEXEC} $<TARGET_FILE:lfd_cli>)
set_tests_properties(mpi.ppo_replicas_identical mpi.trpo_replicas_identical
  mpi.bc_replicas_identical mpi.failing_rank_stops_all mpi.killed_rank_ends_job
  mpi.ppo_resume_bit_exact mpi.trpo_resume_bit_exact mpi.bc_resume_bit_exact mpi.cli_train
  PROPERTIES LABELS mpi TIMEOUT 300)
