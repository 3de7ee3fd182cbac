find_package(GTest REQUIRED)

# Compile settings every test shares, so that one precompiled header serves them all.
function(slung_test_settings target)
  target_link_libraries(${target} PRIVATE slung GTest::gtest_main GTest::gmock slung_options)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}
                             ${PROJECT_BINARY_DIR}/generated)
endfunction()

if(SLUNG_PRECOMPILE_HEADERS)
  add_library(slung_test_pch OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/common/test_pch.cc)
  slung_test_settings(slung_test_pch)
  target_precompile_headers(slung_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h>
                            ${SLUNG_PCH_HEADERS} <filesystem> <fstream> <sstream>)
endif()

# The allocation counter's interposers (tests/common/allocation_counter.h), one copy per
# executable.
add_library(slung_test_support OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/common/allocation_counter.cc)
slung_test_settings(slung_test_support)

# One executable per folder of *_test.cc files, named after the folder
# (tests/systems/framework/ -> systems_framework_test; the top folder -> layering_test), run
# with the source tree's root as working directory. One per folder rather than per file: each
# executable costs a link against every layer, and the tests of a folder share their headers.
file(GLOB_RECURSE SLUNG_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
set(SLUNG_TEST_NAMES "")
foreach(src ${SLUNG_TEST_SOURCES})
  get_filename_component(dir ${src} DIRECTORY)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${dir})
  if(rel STREQUAL "")
    set(name layering_test)
  else()
    string(REPLACE "/" "_" name "${rel}_test")
  endif()
  list(APPEND SLUNG_TEST_NAMES ${name})
  list(APPEND SLUNG_TEST_SOURCES_${name} ${src})
endforeach()
list(REMOVE_DUPLICATES SLUNG_TEST_NAMES)
foreach(name ${SLUNG_TEST_NAMES})
  add_executable(${name} ${SLUNG_TEST_SOURCES_${name}} $<TARGET_OBJECTS:slung_test_support>)
  slung_test_settings(${name})
  if(SLUNG_PRECOMPILE_HEADERS)
    target_precompile_headers(${name} REUSE_FROM slung_test_pch)
  endif()
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()

# The layer table declared by slung_add_layer, for the layering test.
get_property(SLUNG_LAYERS GLOBAL PROPERTY SLUNG_LAYERS)
string(REPLACE ";" "|" SLUNG_LAYERS "${SLUNG_LAYERS}")
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.cc APPEND PROPERTY
             COMPILE_DEFINITIONS "SLUNG_LAYERS=\"${SLUNG_LAYERS}\"")

# Extra test registrations (CLI and installation tests) live beside their sources.
file(GLOB_RECURSE SLUNG_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/tests.cmake)
foreach(f ${SLUNG_TEST_CMAKE})
  include(${f})
endforeach()
