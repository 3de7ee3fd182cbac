cmake_minimum_required(VERSION 3.25)
project(slung VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SLUNG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SLUNG_BUILD_TESTS "Build the tests" ON)
option(SLUNG_FUZZ "Build the libFuzzer targets (clang, ASan + UBSan; make fuzz)" OFF)
option(SLUNG_BUILD_BENCHMARKS "Build the benchmarks" ON)
# Precompiled Eigen, JSON and standard headers: every layer and test parses them, and parsing
# them once per target instead of once per file cuts the build's CPU time. With ccache, set
# CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime.
option(SLUNG_PRECOMPILE_HEADERS "Precompile the common headers of each layer and the tests" ON)
set(SLUNG_PCH_HEADERS <Eigen/Dense> <nlohmann/json.hpp> <algorithm> <cmath> <functional> <map>
    <memory> <string> <vector>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense
             sunnonlinsolfixedpoint)
find_package(NLopt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Threads REQUIRED)
# CSDP (libsdp-dev) solves the Lyapunov LMIs of stability/; it ships no CMake or pkg-config file.
find_library(CSDP_LIBRARY NAMES sdp REQUIRED)
find_path(CSDP_INCLUDE_DIR csdp/declarations.h REQUIRED)
# stability/lmi_solver.cc loads CSDP with dlopen("libsdp.so.0") on its first solve, so that
# commands which certify nothing do not load it (nor LAPACK, BLAS, gfortran): check the soname.
get_filename_component(CSDP_REAL_LIBRARY ${CSDP_LIBRARY} REALPATH)
if(NOT CSDP_REAL_LIBRARY MATCHES "libsdp\\.so\\.0(\\.|$)")
  message(FATAL_ERROR "CSDP: ${CSDP_REAL_LIBRARY} is not libsdp.so.0 (stability/lmi_solver.cc)")
endif()

# Warnings and sanitizers apply to project code only.
add_library(slung_options INTERFACE)
target_compile_options(slung_options INTERFACE -Wall -Wextra -Wpedantic -Werror)
if(SLUNG_SANITIZE)
  # GCC 12's -Wmaybe-uninitialized misfires on instrumented std::regex and std::function
  # internals (GCC bug 105562 family); the warning stays on in the normal build.
  target_compile_options(slung_options INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                         -Wno-maybe-uninitialized)
  target_link_options(slung_options INTERFACE -fsanitize=address,undefined)
endif()
if(SLUNG_FUZZ)
  # Everything instrumented for coverage-guided fuzzing; clang's warnings differ from GCC's, so
  # they do not stop this build.
  target_compile_options(slung_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer -Wno-error)
  target_link_options(slung_options INTERFACE -fsanitize=address,undefined)
endif()

# The library, one static target per layer (docs/architecture.md). A layer links the layers it
# may use PUBLIC (its headers include theirs) and external libraries PRIVATE unless its headers
# need them, so that, e.g., systems/ cannot reach yaml-cpp or the optimisers.
# slung_add_layer(NAME LAYERS <lower layers> PUBLIC <libs> PRIVATE <libs> HEADERS <families>)
# HEADERS names the guarded external header families the layer may include (yaml-cpp, nlopt,
# ipopt, cli11, mpi); tests/layering_test.cc checks every #include against these declarations.
set(SLUNG_LAYER_NAMES "")
function(slung_add_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 L "" "" "LAYERS;PUBLIC;PRIVATE;HEADERS")
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${name}/*.cc)
  add_library(slung_${name} STATIC ${sources})
  add_library(slung::${name} ALIAS slung_${name})
  target_include_directories(slung_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:include/slung>)
  list(TRANSFORM L_LAYERS PREPEND slung_ OUTPUT_VARIABLE layer_targets)
  target_link_libraries(slung_${name} PUBLIC ${layer_targets} ${L_PUBLIC}
                        PRIVATE ${L_PRIVATE} $<BUILD_INTERFACE:slung_options>)
  target_compile_features(slung_${name} PUBLIC cxx_std_20)
  set_target_properties(slung_${name} PROPERTIES EXPORT_NAME ${name}
                        POSITION_INDEPENDENT_CODE ON)
  # One precompiled header, built by systems/, serves every layer compiled with the same
  # flags: each costs ~10 CPU-s and 160 MB. common/ sits below Eigen; design/'s optimiser
  # headers add compile definitions, which a reused header must not differ in.
  if(SLUNG_PRECOMPILE_HEADERS)
    if(name STREQUAL "common")
      set(pch ${SLUNG_PCH_HEADERS})
      list(REMOVE_ITEM pch <Eigen/Dense>)
      target_precompile_headers(slung_${name} PRIVATE ${pch})
    elseif(name STREQUAL "systems" OR name STREQUAL "design")
      target_precompile_headers(slung_${name} PRIVATE ${SLUNG_PCH_HEADERS})
    else()
      target_precompile_headers(slung_${name} REUSE_FROM slung_systems)
    endif()
  endif()
  string(REPLACE ";" "," layers "${L_LAYERS}")
  string(REPLACE ";" "," headers "${L_HEADERS}")
  set_property(GLOBAL APPEND PROPERTY SLUNG_LAYERS "${name}:${layers}:${headers}")
  set(SLUNG_LAYER_NAMES ${SLUNG_LAYER_NAMES} ${name} PARENT_SCOPE)
endfunction()

slung_add_layer(common PUBLIC nlohmann_json::nlohmann_json PRIVATE Threads::Threads)
# The version and source commit every output records (common/version.h), fixed when CMake
# runs. They go into a generated header that only common/version.cc includes and that CMake
# rewrites only when a value changes: a compile definition would change slung_common's flags,
# and with them its precompiled header and every object of the layer, on each new commit.
set(SLUNG_SOURCE_COMMIT "" CACHE STRING
    "Source commit recorded in outputs (default: git describe at configure time)")
set(slung_commit "${SLUNG_SOURCE_COMMIT}")
find_package(Git QUIET)
if(NOT slung_commit AND GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} RESULT_VARIABLE git_result
                  OUTPUT_VARIABLE slung_commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  # Only when CMake runs: re-running it on every commit would relink every target, since
  # every layer links slung_common. `cmake -B build` refreshes the recorded commit.
  if(NOT git_result EQUAL 0)
    set(slung_commit "")
  endif()
endif()
if(NOT slung_commit)
  set(slung_commit "unknown")
endif()
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/generated/slung_version_info.h CONTENT
"// Generated by CMake (top-level CMakeLists.txt) for common/version.cc.
#define SLUNG_VERSION \"${PROJECT_VERSION}\"
#define SLUNG_SOURCE_COMMIT \"${slung_commit}\"
")
target_include_directories(slung_common PRIVATE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
# The tree's paths for tests and benchmarks, in a header rather than compile definitions so
# that the test precompiled header and the other objects do not depend on where the tree is.
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/generated/slung_source_paths.h CONTENT
"// Generated by CMake (top-level CMakeLists.txt) for tests and benchmarks.
#define SLUNG_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\"
#define SLUNG_BINARY_DIR \"${PROJECT_BINARY_DIR}\"
")
message(STATUS "slung ${PROJECT_VERSION}, source ${slung_commit}")
slung_add_layer(systems LAYERS common
  PUBLIC Eigen3::Eigen SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
         SUNDIALS::sunlinsoldense SUNDIALS::sunnonlinsolfixedpoint)
slung_add_layer(analysis LAYERS systems common PRIVATE Threads::Threads)
slung_add_layer(config LAYERS systems common PRIVATE yaml-cpp HEADERS yaml-cpp)
slung_add_layer(closed_loop LAYERS config analysis systems common)
slung_add_layer(stability LAYERS systems common PRIVATE ${CMAKE_DL_LIBS} HEADERS csdp)
slung_add_layer(design LAYERS stability closed_loop config analysis systems common
  PRIVATE NLopt::nlopt PkgConfig::IPOPT HEADERS nlopt ipopt)
slung_add_layer(campaigns LAYERS closed_loop config analysis systems common
  PRIVATE Threads::Threads)
slung_add_layer(reports LAYERS design campaigns stability closed_loop config analysis systems
  common PRIVATE Threads::Threads)
set_property(GLOBAL APPEND PROPERTY SLUNG_LAYERS
  "apps:reports,design,campaigns,stability,closed_loop,config,analysis,systems,common:cli11,mpi")

# slung::slung: every layer.
add_library(slung INTERFACE)
add_library(slung::slung ALIAS slung)
list(TRANSFORM SLUNG_LAYER_NAMES PREPEND slung_ OUTPUT_VARIABLE SLUNG_LAYER_TARGETS)
target_link_libraries(slung INTERFACE ${SLUNG_LAYER_TARGETS})
set_target_properties(slung PROPERTIES EXPORT_NAME slung)

# The command-line tool: two programs from the same sources. `slung` runs every command but
# `design` and sweeps under an MPI launcher, which it hands (execv, same arguments) to
# `slung-full` beside it, so that the other commands neither load nor initialise Open MPI,
# Ipopt, MUMPS and NLopt (apps/slung/full_process.h).
file(GLOB SLUNG_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/slung/*.cc)
if(SLUNG_APP_SOURCES)
  set(SLUNG_APP_SWEEP ${PROJECT_SOURCE_DIR}/apps/slung/sweep_command.cc)
  set(SLUNG_APP_DESIGN_RUN ${PROJECT_SOURCE_DIR}/apps/slung/design_run.cc)
  list(REMOVE_ITEM SLUNG_APP_SOURCES ${SLUNG_APP_SWEEP} ${SLUNG_APP_DESIGN_RUN})
  add_library(slung_cli_objects OBJECT ${SLUNG_APP_SOURCES})
  target_link_libraries(slung_cli_objects PRIVATE slung CLI11::CLI11 slung_options)
  add_executable(slung_full $<TARGET_OBJECTS:slung_cli_objects> ${SLUNG_APP_SWEEP}
                 ${SLUNG_APP_DESIGN_RUN} ${PROJECT_SOURCE_DIR}/apps/slung/handoff/full.cc)
  set_target_properties(slung_full PROPERTIES OUTPUT_NAME slung-full)
  target_link_libraries(slung_full PRIVATE slung CLI11::CLI11 slung_options)
  add_executable(slung_cli $<TARGET_OBJECTS:slung_cli_objects> ${SLUNG_APP_SWEEP}
                 ${PROJECT_SOURCE_DIR}/apps/slung/handoff/light.cc)
  set_target_properties(slung_cli PROPERTIES OUTPUT_NAME slung)
  # Start-up (docs/architecture.md): `slung` carries libstdc++, libgcc, yaml-cpp and SUNDIALS
  # inside (Debian ships their .a) and is not position-independent, so that it loads only libc
  # and libm and relocates almost nothing. The archives follow the layers on the link line (named
  # here, not through `slung`, which CMake expands last), so they resolve the layers'
  # references before the shared libraries behind them.
  set(SLUNG_CLI_STATIC)
  if(NOT SLUNG_SANITIZE AND NOT SLUNG_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    foreach(lib yaml-cpp sundials_cvode sundials_nvecserial sundials_sunlinsoldense
            sundials_sunmatrixdense sundials_sunnonlinsolfixedpoint)
      find_library(SLUNG_STATIC_${lib} NAMES lib${lib}.a)
      if(SLUNG_STATIC_${lib})
        list(APPEND SLUNG_CLI_STATIC ${SLUNG_STATIC_${lib}})
      endif()
    endforeach()
    target_link_options(slung_cli PRIVATE -static-libstdc++ -static-libgcc -no-pie LINKER:-O1)
  endif()
  set(SLUNG_LAYERS_TOP_DOWN ${SLUNG_LAYER_TARGETS})
  list(REVERSE SLUNG_LAYERS_TOP_DOWN)  # a static library before the ones it uses
  target_link_libraries(slung_cli PRIVATE ${SLUNG_LAYERS_TOP_DOWN} ${SLUNG_CLI_STATIC}
                        CLI11::CLI11 slung_options)
  # Only the libraries `slung` calls become its DT_NEEDED entries (not the optimisers that
  # the design layer declares for slung-full).
  target_link_options(slung_cli PRIVATE LINKER:--as-needed)
  add_dependencies(slung_cli slung_full)
endif()

# Optional MPI (Open MPI from Debian) for `mpirun -n K slung sweep`: only slung-full links it,
# the library stays MPI-free. Without it, sweeps run on threads in one process.
option(SLUNG_WITH_MPI "Build slung sweep with MPI support if MPI is found" ON)
if(SLUNG_WITH_MPI AND TARGET slung_full)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    target_compile_definitions(slung_full PRIVATE SLUNG_WITH_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
    target_compile_definitions(slung_cli PRIVATE SLUNG_MPI_IN_FULL_PROCESS)
    target_link_libraries(slung_full PRIVATE MPI::MPI_CXX)
    # Ipopt's MUMPS (libdmumps_seq) exports stubs of MPI_Init, MPI_Comm_rank and MPI_Finalize
    # (its sequential libmpiseq), and the dynamic linker binds each name to the first library
    # in the executable's DT_NEEDED list: Open MPI's libraries must come first.
    target_link_options(slung_full BEFORE PRIVATE LINKER:--push-state,--no-as-needed
                        ${MPI_CXX_LIBRARIES} LINKER:--pop-state)
    message(STATUS "slung sweep: MPI support (${MPIEXEC_EXECUTABLE})")
  else()
    message(STATUS "slung sweep: MPI not found, threads only")
  endif()
endif()

# C++ examples.
file(GLOB SLUNG_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/cpp/*.cc)
foreach(src ${SLUNG_EXAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE slung slung_options)
endforeach()

# libFuzzer targets, one per reader (tests/fuzz/fuzz_targets.h); `make fuzz` runs them.
if(SLUNG_FUZZ)
  # The targets' code is compiled once and linked into each program; only the small main,
  # which names its target, is compiled per program.
  add_library(slung_fuzz_targets OBJECT tests/fuzz/fuzz_targets.cc)
  target_include_directories(slung_fuzz_targets PRIVATE ${PROJECT_SOURCE_DIR}
                             ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(slung_fuzz_targets PRIVATE slung_campaigns slung_options)
  foreach(target scenario schedule design sweep journal simulate)
    add_executable(fuzz_${target} tests/fuzz/libfuzzer_main.cc
                   $<TARGET_OBJECTS:slung_fuzz_targets>)
    target_compile_definitions(fuzz_${target} PRIVATE SLUNG_FUZZ_TARGET="${target}")
    target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR}
                               ${PROJECT_BINARY_DIR}/generated)
    target_link_libraries(fuzz_${target} PRIVATE slung_campaigns slung_options)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(SLUNG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The Python module (python/, docs/python.md); skipped with a message without Python.
option(SLUNG_BUILD_PYTHON "Build the Python module slung (pybind11)" ON)
if(SLUNG_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(SLUNG_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Installation: headers, library and a CMake package (find_package(slung) -> slung::slung).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
foreach(dir ${SLUNG_LAYER_NAMES})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION include/slung/${dir}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(TARGETS slung ${SLUNG_LAYER_TARGETS} EXPORT slungTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(TARGET slung_cli)
  install(TARGETS slung_cli slung_full RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT slungTargets NAMESPACE slung:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/slung)
configure_package_config_file(cmake/slungConfig.cmake.in
  ${CMAKE_BINARY_DIR}/slungConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/slung)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/slungConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/slungConfig.cmake ${CMAKE_BINARY_DIR}/slungConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/slung)
# find_package(slung) straight from this build tree: -Dslung_DIR=<build directory>. The layers
# link the warning options privately; a static library's private links stay in its link
# interface, so the (compile-options-only) target joins the export set.
install(TARGETS slung_options EXPORT slungTargets)
export(EXPORT slungTargets NAMESPACE slung:: FILE ${CMAKE_BINARY_DIR}/slungTargets.cmake)

# pkg-config files for builds without CMake: the installed one and one for this build tree
# (PKG_CONFIG_PATH=<build directory>). Static libraries, so every layer is listed, top first.
set(SLUNG_PC_LIBS "")
foreach(layer reports design campaigns stability closed_loop config analysis systems common)
  string(APPEND SLUNG_PC_LIBS " -lslung_${layer}")
endforeach()
string(STRIP "${SLUNG_PC_LIBS}" SLUNG_PC_LIBS)
set(SLUNG_PC_PREFIX ${CMAKE_INSTALL_PREFIX})
set(SLUNG_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
set(SLUNG_PC_INCLUDEDIR "\${prefix}/include/slung")
configure_file(cmake/slung.pc.in ${CMAKE_BINARY_DIR}/pkgconfig-install/slung.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/pkgconfig-install/slung.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
set(SLUNG_PC_PREFIX ${CMAKE_BINARY_DIR})
set(SLUNG_PC_LIBDIR ${CMAKE_BINARY_DIR})
set(SLUNG_PC_INCLUDEDIR ${PROJECT_SOURCE_DIR})
configure_file(cmake/slung.pc.in ${CMAKE_BINARY_DIR}/slung.pc @ONLY)
