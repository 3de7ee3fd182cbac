# Runs one campaign in one process and on 2 MPI ranks and requires byte-identical outputs;
# then interrupts a 2-rank run (--limit) and resumes it on 2 ranks.
# Inputs: SLUNG (the slung binary), MPIEXEC (mpirun), WORK_DIR (scratch, wiped).
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
# Short flights in turbulence, so that every flight depends on its own seed.
file(WRITE ${WORK_DIR}/scenario.yaml
  "payload: {mass: 0.5}\n"
  "wind: {mean: [1, 0, 0], turbulence: {sigma: [0.6, 0.6, 0.3]}}\n"
  "simulation: {duration: 3}\n")
file(WRITE ${WORK_DIR}/sweep.yaml
  "scenario: scenario.yaml\nseed: 77\nflights: 24\nparameters:\n"
  "  - key: payload.mass\n    uniform: {min: 0.3, max: 1.2}\n"
  "  - key: controller.initial_mass_estimate\n    normal: {mean: 0.4, std: 0.1}\n")

# Root in CI containers; the isolated launcher needs no ssh; no shared-memory single copy
# (needs ptrace, which containers often forbid).
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
set(ENV{OMPI_MCA_btl_vader_single_copy_mechanism} none)
# In sanitizer builds (make test SANITIZE=1) Open MPI's own allocations at exit are not ours.
set(ENV{ASAN_OPTIONS} "detect_leaks=0")
set(MPI_RUN ${MPIEXEC} --oversubscribe --mca plm isolated -n 2)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  WORKING_DIRECTORY ${WORK_DIR})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

function(expect_same a b)
  foreach(f flights.csv summary.json summary.md)
    file(SHA256 ${WORK_DIR}/${a}/${f} ha)
    file(SHA256 ${WORK_DIR}/${b}/${f} hb)
    if(NOT ha STREQUAL hb)
      message(FATAL_ERROR "${a}/${f} and ${b}/${f} differ")
    endif()
  endforeach()
endfunction()

run(${SLUNG} sweep sweep.yaml --out single --jobs 1 --no-plots)
run(${MPI_RUN} ${SLUNG} sweep sweep.yaml --out mpi --jobs 1 --no-plots)
# Rank 0 reports the world: proves the ranks split the campaign rather than each flying all.
if(NOT out MATCHES "flew 24 flights \\(0 resumed from the journal\\)[^\n]* x 2 ranks")
  message(FATAL_ERROR "the 2-rank run did not report 24 flights over 2 ranks:\n${out}")
endif()
expect_same(single mpi)
foreach(r 0 1)
  if(NOT EXISTS ${WORK_DIR}/mpi/journal/rank-${r}.jsonl)
    message(FATAL_ERROR "rank ${r} wrote no journal")
  endif()
endforeach()

# Interrupted after 4 flights per rank, resumed on 2 ranks: 16 flown, 8 resumed.
run(${MPI_RUN} ${SLUNG} sweep sweep.yaml --out resumed --jobs 1 --no-plots --limit 4)
if(EXISTS ${WORK_DIR}/resumed/flights.csv)
  message(FATAL_ERROR "an unfinished campaign wrote flights.csv")
endif()
run(${MPI_RUN} ${SLUNG} sweep sweep.yaml --out resumed --jobs 1 --no-plots)
if(NOT out MATCHES "flew 16 flights \\(8 resumed from the journal\\)")
  message(FATAL_ERROR "the resumed 2-rank run did not fly exactly the 16 missing flights:\n${out}")
endif()
expect_same(single resumed)
message(STATUS "2 MPI ranks: outputs identical to one process, resume flies only the rest")
