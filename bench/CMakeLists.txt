file(GLOB SLUNG_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${SLUNG_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE slung benchmark::benchmark benchmark::benchmark_main
                        slung_options)
  target_compile_definitions(${name} PRIVATE SLUNG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
