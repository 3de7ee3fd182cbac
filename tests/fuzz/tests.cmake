# The fuzz targets' code joins the corpus replay test (built with the normal compiler).
target_sources(fuzz_test PRIVATE ${CMAKE_CURRENT_LIST_DIR}/fuzz_targets.cc)
