# `mpirun -n 2 slung sweep` gives the same files as one process, and resumes. Only
# when the CLI was built with MPI (top-level CMakeLists.txt: SLUNG_WITH_MPI and MPI found).
if(TARGET slung_cli AND MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME apps_sweep_mpi_test
    COMMAND ${CMAKE_COMMAND}
      -DSLUNG=$<TARGET_FILE:slung_cli>
      -DMPIEXEC=${MPIEXEC_EXECUTABLE}
      -DWORK_DIR=${PROJECT_BINARY_DIR}/sweep_mpi_test
      -P ${CMAKE_CURRENT_LIST_DIR}/sweep_mpi_test.cmake)
  set_tests_properties(apps_sweep_mpi_test PROPERTIES TIMEOUT 300)
endif()
