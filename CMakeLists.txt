cmake_minimum_required(VERSION 3.18...3.31)
project(sparsecoord VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Eigen comes from PyPI (cmeel-eigen), whose prefix CMake does not search by itself.
find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
execute_process(
  COMMAND "${Python_EXECUTABLE}" -m cmeel cmake
  OUTPUT_VARIABLE SPARSECOORD_CMEEL_PREFIX
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(SPARSECOORD_CMEEL_PREFIX)
  list(APPEND CMAKE_PREFIX_PATH "${SPARSECOORD_CMEEL_PREFIX}")
endif()
find_package(Eigen3 3.4 CONFIG QUIET)
if(NOT Eigen3_FOUND)
  message(FATAL_ERROR
    "Eigen 3.4 was not found. The core takes it from PyPI: `pip install cmeel-eigen`, then pass its "
    "prefix, printed by `python -m cmeel cmake`, as -DCMAKE_PREFIX_PATH=... (or set Eigen3_DIR to a "
    "directory holding Eigen3Config.cmake). This build looked for `${Python_EXECUTABLE} -m cmeel cmake` "
    "and got '${SPARSECOORD_CMEEL_PREFIX}'.")
endif()

# Memory-safety build (scripts/sanitize-tests): AddressSanitizer and UndefinedBehaviorSanitizer
# on the core and the module. Off by default. The flags are PUBLIC on the core (and exported with
# it), so whatever links it (the module, a C++ consumer of the installed package) is compiled and
# linked the same way: Eigen picks its allocator by __SANITIZE_ADDRESS__ (hand-made aligned malloc
# under ASan, plain malloc otherwise), so an uninstrumented consumer freeing an Eigen matrix that
# the instrumented core allocated would free a pointer malloc never returned.
option(SPARSECOORD_SANITIZE "Build the core and the module with ASan and UBSan" OFF)
set(SPARSECOORD_SANITIZE_FLAGS
  -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
set(SPARSECOORD_SANITIZE_LINK_FLAGS ${SPARSECOORD_SANITIZE_FLAGS})
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # Clang links its ASan runtime statically into executables unless told otherwise; the shared
  # one is what gets preloaded into Python and its children, and a process may hold only one.
  list(APPEND SPARSECOORD_SANITIZE_LINK_FLAGS -shared-libasan)
endif()
# In a wheel, the C++ package goes under site-packages/sparsecoord/ (headers, library, config).
if(SKBUILD)
  set(SPARSECOORD_INSTALL_ROOT sparsecoord/)
else()
  set(SPARSECOORD_INSTALL_ROOT "")
endif()

# Warnings (GCC and Clang): the core is compiled with -Wall -Wextra -Wpedantic -Wconversion, and
# with -Werror unless SPARSECOORD_WERROR is OFF (a compiler newer than the ones the code was
# checked with, GCC 12 and Clang 14, may warn about more: turn it off to build anyway). Clang's
# -Wconversion also covers sign conversions (int indices into std::vector and the like), which
# GCC's leaves out in C++: -Wno-sign-conversion keeps the two compilers' sets the same. Eigen's
# headers come from an imported target, so they are system headers and their warnings are not
# reported. The module gets the same warnings except -Wpedantic, and never -Werror: its warnings
# may come from nanobind's headers, whose version the build does not pin (docs/cpp.md).
option(SPARSECOORD_WERROR "Treat compiler warnings in the C++ core as errors" ON)
set(SPARSECOORD_WARNINGS "")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(SPARSECOORD_WARNINGS -Wall -Wextra -Wconversion)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    list(APPEND SPARSECOORD_WARNINGS -Wno-sign-conversion)
  endif()
endif()

# --- the core: a plain C++ library, usable without Python -----------------------------
set(SPARSECOORD_CORE_SOURCES
  cpp/src/interrupt.cpp
  cpp/src/progress.cpp
  cpp/src/layout.cpp
  cpp/src/game.cpp
  cpp/src/vector_game.cpp
  cpp/src/solo_model.cpp
  cpp/src/rollout.cpp
  cpp/src/individual.cpp
  cpp/src/transition_stats.cpp
  cpp/src/grouped_stats.cpp
  cpp/src/sampling.cpp
  cpp/src/difference.cpp
  cpp/src/ground_metric.cpp
  cpp/src/transport.cpp
  cpp/src/continued_identification.cpp
  cpp/src/augmented_state.cpp
  cpp/src/coordination.cpp
  cpp/src/policy.cpp
  cpp/src/learner.cpp
  cpp/src/q_average.cpp
  cpp/src/repeated_sum.cpp
  cpp/src/cycle.cpp
  cpp/src/collision_coordination.cpp
  cpp/src/ddl.cpp
  cpp/src/student_t.cpp
  cpp/src/cq.cpp
  cpp/src/changed_similarity.cpp
  cpp/src/mtga.cpp
  cpp/src/baselines.cpp
  cpp/src/presets.cpp
)
add_library(sparsecoord_core STATIC ${SPARSECOORD_CORE_SOURCES})
add_library(sparsecoord::core ALIAS sparsecoord_core)
set_target_properties(sparsecoord_core PROPERTIES EXPORT_NAME core)
target_include_directories(sparsecoord_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:${SPARSECOORD_INSTALL_ROOT}include>)
find_package(Threads REQUIRED)
target_link_libraries(sparsecoord_core PUBLIC Eigen3::Eigen Threads::Threads)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(sparsecoord_core PRIVATE ${SPARSECOORD_WARNINGS} -Wpedantic)
  if(SPARSECOORD_WERROR)
    target_compile_options(sparsecoord_core PRIVATE -Werror)
  endif()
endif()
if(SPARSECOORD_SANITIZE)
  target_compile_options(sparsecoord_core PUBLIC ${SPARSECOORD_SANITIZE_FLAGS})
  target_link_options(sparsecoord_core PUBLIC ${SPARSECOORD_SANITIZE_LINK_FLAGS})
endif()

# --- the Python module ------------------------------------------------------------------
if(SKBUILD)
  find_package(nanobind CONFIG REQUIRED)
  set(SPARSECOORD_BINDING_SOURCES
    cpp/bindings/module.cpp
    cpp/bindings/bind_layout.cpp
    cpp/bindings/bind_game.cpp
    cpp/bindings/bind_vector_game.cpp
    cpp/bindings/convert.cpp
    cpp/bindings/bind_learner.cpp
    cpp/bindings/bind_transport.cpp
    cpp/bindings/bind_competitors.cpp
    cpp/bindings/bind_progress.cpp
    cpp/bindings/bind_policy.cpp
  )
  nanobind_add_module(_core NB_STATIC ${SPARSECOORD_BINDING_SOURCES})
  target_link_libraries(_core PRIVATE sparsecoord_core)
  # The core's calls to itself bind inside the module (no PLT indirection for interposition
  # the module never needs): its hot loops call small functions of other files every step.
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE)
    target_link_options(_core PRIVATE -Wl,-Bsymbolic-functions)
  endif()
  target_compile_options(_core PRIVATE ${SPARSECOORD_WARNINGS})
  if(SPARSECOORD_SANITIZE)
    target_compile_options(_core PRIVATE ${SPARSECOORD_SANITIZE_FLAGS})
    target_link_options(_core PRIVATE ${SPARSECOORD_SANITIZE_LINK_FLAGS})
  endif()
  install(TARGETS _core LIBRARY DESTINATION sparsecoord)
  # The module's type stub is a committed file, python/sparsecoord/_core.pyi, which the wheel
  # takes from wheel.packages like the Python sources; it is not generated here (so the build
  # never imports the module it builds), and tests/test_stubs.py fails when it differs from what
  # nanobind.stubgen makes of the built module (regenerating it: docs/cpp.md). Only the PEP 561
  # marker is written here.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/py.typed "")
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/py.typed DESTINATION sparsecoord)
endif()

# --- a CMake package, so C++ tools can find_package(sparsecoord) and link the core ------
include(CMakePackageConfigHelpers)
install(TARGETS sparsecoord_core EXPORT sparsecoordTargets
        ARCHIVE DESTINATION ${SPARSECOORD_INSTALL_ROOT}lib)
install(DIRECTORY cpp/include/sparsecoord DESTINATION ${SPARSECOORD_INSTALL_ROOT}include)
install(EXPORT sparsecoordTargets NAMESPACE sparsecoord::
        DESTINATION ${SPARSECOORD_INSTALL_ROOT}lib/cmake/sparsecoord)
# The built-in layout files, for sparsecoord_LAYOUTS_DIR: in a wheel, the sparsecoord_games
# package beside sparsecoord/ (wheel.packages puts it there); in a plain install, share/.
if(SKBUILD)
  set(SPARSECOORD_LAYOUTS_INSTALL_DIR sparsecoord_games/layouts)
else()
  set(SPARSECOORD_LAYOUTS_INSTALL_DIR share/sparsecoord/layouts)
  install(DIRECTORY plugins/sparsecoord_games/layouts/ DESTINATION ${SPARSECOORD_LAYOUTS_INSTALL_DIR})
endif()
configure_package_config_file(cmake/sparsecoordConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/sparsecoordConfig.cmake
  INSTALL_DESTINATION ${SPARSECOORD_INSTALL_ROOT}lib/cmake/sparsecoord
  PATH_VARS SPARSECOORD_LAYOUTS_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sparsecoordConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sparsecoordConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/sparsecoordConfigVersion.cmake
        DESTINATION ${SPARSECOORD_INSTALL_ROOT}lib/cmake/sparsecoord)
