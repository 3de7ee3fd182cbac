# Builds examples/external_project against the build tree itself (find_package(slung) with
# slung_DIR pointing at the build directory, no install), and compiles its diagram program with
# pkg-config and the build tree's slung.pc; runs both.
file(REMOVE_RECURSE ${WORK_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)
run(${CMAKE_COMMAND} -S ${SLUNG_SOURCE_DIR}/examples/external_project -B ${WORK_DIR}/cmake
    -Dslung_DIR=${SLUNG_BINARY_DIR} -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/cmake -j2)
run(${WORK_DIR}/cmake/fly_scenario ${SLUNG_SOURCE_DIR}/examples/scenarios/paper-p2p-1kg.yaml)
run(sh -c "PKG_CONFIG_PATH='${SLUNG_BINARY_DIR}' c++ -std=c++20 -O1 \
  '${SLUNG_SOURCE_DIR}/examples/external_project/main.cc' -o '${WORK_DIR}/damped_oscillator' \
  $(PKG_CONFIG_PATH='${SLUNG_BINARY_DIR}' pkg-config --cflags --libs slung)")
run(${WORK_DIR}/damped_oscillator)
