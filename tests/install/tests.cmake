# Installs slung into a scratch prefix and builds examples/external_project against it with
# find_package(slung), then runs the result.
if(SLUNG_SANITIZE)
  return()  # the sanitized library cannot be linked by a plain external build
endif()
add_test(NAME install_find_package_test
  COMMAND ${CMAKE_COMMAND}
    -DSLUNG_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DSLUNG_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${PROJECT_BINARY_DIR}/install_test
    -P ${CMAKE_CURRENT_LIST_DIR}/install_test.cmake)
set_tests_properties(install_find_package_test PROPERTIES TIMEOUT 600)
add_test(NAME install_build_tree_test
  COMMAND ${CMAKE_COMMAND}
    -DSLUNG_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DSLUNG_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${PROJECT_BINARY_DIR}/build_tree_test
    -P ${CMAKE_CURRENT_LIST_DIR}/build_tree_test.cmake)
set_tests_properties(install_build_tree_test PROPERTIES TIMEOUT 600)
