find_package(GTest REQUIRED)

# Compile settings every test shares, so that one precompiled header serves them all.
function(slung_test_settings target)
  target_link_libraries(${target} PRIVATE slung GTest::gtest_main GTest::gmock slung_options)
  target_compile_definitions(${target} PRIVATE SLUNG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             SLUNG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
endfunction()

if(SLUNG_PRECOMPILE_HEADERS)
  add_library(slung_test_pch OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/common/test_pch.cc)
  slung_test_settings(slung_test_pch)
  target_precompile_headers(slung_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h>
                            ${SLUNG_PCH_HEADERS} <filesystem> <fstream> <sstream>)
endif()

# One executable per *_test.cc, named after its path (tests/systems/framework/diagram_test.cc ->
# framework_diagram_test), run with the source tree's root as working directory.
file(GLOB_RECURSE SLUNG_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${SLUNG_TEST_SOURCES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
  string(REPLACE "/" "_" name ${rel})
  string(REPLACE ".cc" "" name ${name})
  add_executable(${name} ${src})
  slung_test_settings(${name})
  if(SLUNG_PRECOMPILE_HEADERS)
    target_precompile_headers(${name} REUSE_FROM slung_test_pch)
  endif()
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()

# The layer table declared by slung_add_layer, for the layering test.
get_property(SLUNG_LAYERS GLOBAL PROPERTY SLUNG_LAYERS)
string(REPLACE ";" "|" SLUNG_LAYERS "${SLUNG_LAYERS}")
target_compile_definitions(layering_test PRIVATE "SLUNG_LAYERS=\"${SLUNG_LAYERS}\"")

# Extra test registrations (CLI and installation tests) live beside their sources.
file(GLOB_RECURSE SLUNG_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/tests.cmake)
foreach(f ${SLUNG_TEST_CMAKE})
  include(${f})
endforeach()
