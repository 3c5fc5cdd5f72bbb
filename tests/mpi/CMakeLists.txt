# Distributed runs (TALUS_MPI): each test runs mpiexec on 1, 2 or 3 ranks (--oversubscribe: more ranks
# than cores), has a TIMEOUT so that a hang fails instead of stalling CI, and is labelled `mpi`
# (ctest -L mpi). Open MPI refuses to run as root without the two OMPI_ALLOW_RUN_AS_ROOT variables (CI
# containers run as root); single-copy off: containers often forbid the ptrace-based shared-memory copy.
set(_mpi_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none;OMP_NUM_THREADS=1")
set(_mpiexec ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_PREFLAGS})
function(talus_mpi_test name ranks)
  cmake_parse_arguments(T "" "" "COMMAND;ENV" ${ARGN})
  add_test(NAME ${name} COMMAND ${T_COMMAND})
  set_tests_properties(${name} PROPERTIES TIMEOUT 60 LABELS mpi PROCESSORS ${ranks}
                       ENVIRONMENT "${_mpi_env};${T_ENV}")
endfunction()

add_executable(test_mpi test_mpi.cpp)
target_link_libraries(test_mpi PRIVATE talus_blocks talus_mpi GTest::gtest)
target_include_directories(test_mpi PRIVATE ${PROJECT_SOURCE_DIR}/tests/blocks)
foreach(n 1 2 3)
  talus_mpi_test(mpi_comm_and_cut_${n} ${n} COMMAND ${_mpiexec} ${MPIEXEC_NUMPROC_FLAG} ${n} $<TARGET_FILE:test_mpi>)
  talus_mpi_test(mpi_cli_cut_${n} ${n} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_cut.sh $<TARGET_FILE:talus>
                 ${PROJECT_SOURCE_DIR}/cases/default.toml ${CMAKE_CURRENT_BINARY_DIR}/cli_cut_${n} ${n} ${_mpiexec})
endforeach()

set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_run.sh)
set(_out ${CMAKE_CURRENT_BINARY_DIR}/out)
# More ranks than pieces of the cut: exit 2 on every rank with the bound, not a hang.
talus_mpi_test(mpi_too_many_ranks 3 COMMAND ${_check} 2 "run this case on at most 2 ranks" ${_out}/too_many --
               ${_mpiexec} ${MPIEXEC_NUMPROC_FLAG} 3 $<TARGET_FILE:talus> cut ${CMAKE_CURRENT_SOURCE_DIR}/two_blocks.toml
               --out ${_out}/too_many)
# A bad case file: every rank meets the error; it reads as in a serial run (no rank prefix), exit 2.
talus_mpi_test(mpi_bad_case 2 COMMAND ${_check} 2 "bad input: .*negative_spacing.toml" ${_out}/bad --
               ${_mpiexec} ${MPIEXEC_NUMPROC_FLAG} 2 $<TARGET_FILE:talus> run ${PROJECT_SOURCE_DIR}/cases/bad/negative_spacing.toml
               --out ${_out}/bad)
# One rank fails at the start of the cut, the others reach the agreement: every rank exits 3 with the message.
talus_mpi_test(mpi_rank_fails 3 COMMAND ${_check} 3 "numerical failure: .*default.toml: rank 2 of 3: failure injected on rank 2" ${_out}/fails --
               ${_mpiexec} ${MPIEXEC_NUMPROC_FLAG} 3 $<TARGET_FILE:talus> cut ${PROJECT_SOURCE_DIR}/cases/default.toml
               --out ${_out}/fails
               ENV "TALUS_FAIL_RANK=2;TALUS_FAIL_STAGE=cut")
# One rank fails instead of a data collective the others are inside: after TALUS_MPI_ABORT_AFTER seconds it
# aborts the job with the failure's exit code (2, an InputError).
talus_mpi_test(mpi_rank_fails_in_collective 2 COMMAND ${_check} 2 "did not reach the agreement within 2 s" ${_out}/abort --
               ${_mpiexec} ${MPIEXEC_NUMPROC_FLAG} 2 $<TARGET_FILE:talus> cut ${PROJECT_SOURCE_DIR}/cases/default.toml
               --out ${_out}/abort
               ENV "TALUS_FAIL_RANK=1;TALUS_FAIL_COLLECTIVE=1;TALUS_MPI_ABORT_AFTER=2")
if(TALUS_PETSC)
  # The flow stage with PETSc's KSP under mpirun: Snow's tensor (cases/flow/snow_three_sets.toml) on rank 0.
  talus_mpi_test(mpi_flow_petsc 2 COMMAND ${_check} 0 "results in" ${_out}/flow --
                 ${_mpiexec} ${MPIEXEC_NUMPROC_FLAG} 2 $<TARGET_FILE:talus> run ${PROJECT_SOURCE_DIR}/cases/flow/snow_three_sets.toml
                 --set flow.solver=\"petsc\" --out ${_out}/flow)
endif()
if(TALUS_PETSC)
  # The PETSc solver's unit tests (tests/flow/test_petsc.cpp), labelled with the distributed tests.
  talus_mpi_test(mpi_flow_petsc_solver 1 COMMAND $<TARGET_FILE:test_flow_petsc>)
endif()
