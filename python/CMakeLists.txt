# The Python module `slung` (docs/python.md): a pybind11 extension `slung._slung` and the
# package's Python files, laid out in <build>/python/slung so that PYTHONPATH=<build>/python
# imports it from the build tree. Debian's interpreter by default, since pybind11-dev and
# python3-numpy are built for it (a pyenv or virtualenv `python3` earlier on PATH has neither).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter the slung module is built for")
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module slung: skipped (needs python3-dev, python3-numpy and "
                 "pybind11-dev; scripts/install-deps installs them)")
  return()
endif()
message(STATUS "Python module slung: ${Python3_EXECUTABLE} (${Python3_VERSION}), "
               "pybind11 ${pybind11_VERSION}")

set(SLUNG_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
# A few translation units: pybind11 headers are heavy, so the bindings are grouped by theme.
pybind11_add_module(slung_python MODULE NO_EXTRAS
  src/module.cc src/flights.cc src/framework.cc src/blocks.cc src/analysis.cc
  src/campaigns.cc)
target_link_libraries(slung_python PRIVATE slung slung_options)
target_include_directories(slung_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The bindings are glue around the compiled library: -O1 cuts their compile time, while the
# flights themselves run in the -O3 library.
target_compile_options(slung_python PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O1>)
set_target_properties(slung_python PROPERTIES OUTPUT_NAME _slung
  LIBRARY_OUTPUT_DIRECTORY ${SLUNG_PYTHON_DIR}/slung CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
file(GLOB SLUNG_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/slung/*.py)
foreach(f ${SLUNG_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${SLUNG_PYTHON_DIR}/slung/${name} COPYONLY)
endforeach()

# The interpreter's site directory under the install prefix: with the default prefix
# /usr/local, Debian's python3 finds the package there without PYTHONPATH.
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import sysconfig; print('dist-packages' if 'dist-packages' in sysconfig.get_path('platlib') else 'site-packages')"
  OUTPUT_VARIABLE slung_site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(SLUNG_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${slung_site}"
    CACHE STRING "Where cmake --install puts the slung package (relative to the prefix)")
install(TARGETS slung_python LIBRARY DESTINATION ${SLUNG_PYTHON_INSTALL_DIR}/slung)
install(FILES ${SLUNG_PYTHON_FILES} DESTINATION ${SLUNG_PYTHON_INSTALL_DIR}/slung)

if(SLUNG_BUILD_TESTS)
  set(slung_py_env "PYTHONPATH=${SLUNG_PYTHON_DIR}" "MPLBACKEND=Agg"
      "SLUNG_CLI=$<TARGET_FILE:slung_cli>" "SLUNG_TEST_OUT=${PROJECT_BINARY_DIR}/python-test-out")
  if(SLUNG_SANITIZE)
    # An instrumented module in the uninstrumented interpreter: AddressSanitizer's runtime must
    # be loaded first, with libstdc++ beside it (its __cxa_throw interceptor needs the real one
    # at start), and the interpreter's own allocations at exit are no leaks of slung's.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE slung_libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                    OUTPUT_VARIABLE slung_libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND slung_py_env "LD_PRELOAD=${slung_libasan} ${slung_libstdcxx}"
         "ASAN_OPTIONS=detect_leaks=0")
  endif()
  add_test(NAME python_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_pytest PROPERTIES ENVIRONMENT "${slung_py_env}")
  file(GLOB SLUNG_PYTHON_EXAMPLES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/python/*.py)
  foreach(example ${SLUNG_PYTHON_EXAMPLES})
    get_filename_component(name ${example} NAME_WE)
    add_test(NAME python_example_${name}
             COMMAND ${Python3_EXECUTABLE} ${example} --out
                     ${PROJECT_BINARY_DIR}/python-examples/${name}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_example_${name} PROPERTIES ENVIRONMENT "${slung_py_env}")
  endforeach()
endif()
