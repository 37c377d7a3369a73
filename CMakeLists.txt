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
find_package(Eigen3 3.4 CONFIG REQUIRED)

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
if(SPARSECOORD_SANITIZE)
  # What Python needs preloaded to import the instrumented module (for the stub, below): the
  # ASan runtime, and the C++ runtime, without which ASan cannot intercept the first throw.
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(_asan_names "libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so" libclang_rt.asan.so)
  else()
    set(_asan_names libasan.so)
  endif()
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-runtime-dir
                  OUTPUT_VARIABLE _runtime_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  set(SPARSECOORD_SANITIZE_PRELOAD "")
  foreach(_name IN LISTS _asan_names)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${_name}
                    OUTPUT_VARIABLE _path OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT IS_ABSOLUTE "${_path}" AND EXISTS "${_runtime_dir}/${_name}")
      set(_path "${_runtime_dir}/${_name}")
    endif()
    if(IS_ABSOLUTE "${_path}" AND EXISTS "${_path}")
      list(APPEND SPARSECOORD_SANITIZE_PRELOAD "${_path}")
      break()
    endif()
  endforeach()
  if(NOT SPARSECOORD_SANITIZE_PRELOAD)
    message(WARNING "No ASan runtime found for ${CMAKE_CXX_COMPILER}: the stub step will fail")
  endif()
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE _path OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(IS_ABSOLUTE "${_path}" AND EXISTS "${_path}")
    list(APPEND SPARSECOORD_SANITIZE_PRELOAD "${_path}")
  endif()
  list(JOIN SPARSECOORD_SANITIZE_PRELOAD ":" SPARSECOORD_SANITIZE_PRELOAD)
  message(STATUS "Sanitizers on; runtime preloaded for the stub: ${SPARSECOORD_SANITIZE_PRELOAD}")
endif()

# In a wheel, the C++ package goes under site-packages/sparsecoord/ (headers, library, config).
if(SKBUILD)
  set(SPARSECOORD_INSTALL_ROOT sparsecoord/)
else()
  set(SPARSECOORD_INSTALL_ROOT "")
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
  cpp/src/metric.cpp
  cpp/src/continued_identification.cpp
  cpp/src/coordination.cpp
  cpp/src/policy.cpp
  cpp/src/learner.cpp
  cpp/src/q_average.cpp
  cpp/src/cycle.cpp
  cpp/src/collision_coordination.cpp
  cpp/src/ddl.cpp
  cpp/src/student_t.cpp
  cpp/src/cq.cpp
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
target_link_libraries(sparsecoord_core PUBLIC Eigen3::Eigen)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(sparsecoord_core PRIVATE -Wall -Wextra -Wpedantic)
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
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(_core PRIVATE -Wall -Wextra)
  endif()
  if(SPARSECOORD_SANITIZE)
    target_compile_options(_core PRIVATE ${SPARSECOORD_SANITIZE_FLAGS})
    target_link_options(_core PRIVATE ${SPARSECOORD_SANITIZE_LINK_FLAGS})
  endif()
  install(TARGETS _core LIBRARY DESTINATION sparsecoord)
  if(NOT SPARSECOORD_SANITIZE)
    nanobind_add_stub(_core_stub
      MODULE _core
      OUTPUT _core.pyi
      PYTHON_PATH $<TARGET_FILE_DIR:_core>
      DEPENDS _core
      MARKER_FILE py.typed)
  else()
    # The same stub, generated with the sanitizer runtimes preloaded (nanobind_add_stub finds
    # them only for some compilers and nanobind versions: not for Clang 14, for one).
    add_custom_command(
      OUTPUT _core.pyi py.typed
      COMMAND ${CMAKE_COMMAND} -E env "LD_PRELOAD=${SPARSECOORD_SANITIZE_PRELOAD}" ASAN_OPTIONS=detect_leaks=0
              "${Python_EXECUTABLE}" -m nanobind.stubgen -q -i $<TARGET_FILE_DIR:_core> -M py.typed -m _core -o _core.pyi
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
      DEPENDS _core)
    add_custom_target(_core_stub ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi)
  endif()
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi ${CMAKE_CURRENT_BINARY_DIR}/py.typed
          DESTINATION sparsecoord)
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
