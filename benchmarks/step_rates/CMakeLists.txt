# The C++ driver of benchmarks/bench_step_cpp.py: Game::step and VectorGame::step timed in one
# process, against the installed core (the same find_package as examples/cpp-consumer).
cmake_minimum_required(VERSION 3.18)
project(sparsecoord_step_rates LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(sparsecoord 0.1 CONFIG REQUIRED)
add_executable(step_rates main.cpp)
target_link_libraries(step_rates PRIVATE sparsecoord::core)
