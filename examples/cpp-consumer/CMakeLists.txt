# A C++ tool embedding sparsecoord's core: find_package, link, run DDL on a layout file.
cmake_minimum_required(VERSION 3.18)
project(sparsecoord_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(sparsecoord 0.1 CONFIG REQUIRED)
add_executable(ddl_on_layout main.cpp)
target_link_libraries(ddl_on_layout PRIVATE sparsecoord::core)
