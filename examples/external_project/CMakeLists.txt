# A project outside slung that composes its own diagram against the installed package:
#   cmake -S examples/external_project -B /tmp/ext -DCMAKE_PREFIX_PATH=<slung install prefix>
cmake_minimum_required(VERSION 3.25)
project(slung_external_example LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(slung REQUIRED)
# A diagram of its own needs only the systems layer: no YAML, no optimisers.
add_executable(damped_oscillator main.cc)
target_link_libraries(damped_oscillator PRIVATE slung::systems)
# Scenario files and flights need the whole library.
add_executable(fly_scenario fly_scenario.cc)
target_link_libraries(fly_scenario PRIVATE slung::slung)
