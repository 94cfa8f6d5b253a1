cmake_minimum_required(VERSION 3.25)
project(dustagg VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# No -ffast-math: the energy ledger and bit-identical restarts need IEEE arithmetic.
add_compile_options(-Wall -Wextra -Wpedantic)
# No fused multiply-add contraction: the same source gives the same bits on every CPU, which
# the reproducible generators and bit-identical restarts rely on.
add_compile_options(-ffp-contract=off)
# sqrt without errno: lets the compiler emit the sqrt instruction inline (same results).
add_compile_options(-fno-math-errno)
# Floating-point operations never trap here (no exception handlers are installed): this lets
# the compiler evaluate both sides of a selection, which the SIMD batch of contact steps
# needs (physics/contact_step_batch.hpp). Values are unchanged (Clang's default; checked on
# the state files of runs, docs/performance.md).
add_compile_options(-fno-trapping-math)

# x86-64-v3 (AVX2, BMI2, ...; every x86 CPU since about 2015): three-operand instructions and
# wider registers make the contact pass 1.07x faster on one core. The bits stay the same,
# since contraction to FMA is off and nothing is reassociated. AUTO uses it when the machine
# that builds can run it, so a binary taken to an older CPU may stop with "illegal
# instruction": build there with -DDUSTAGG_X86_64_V3=OFF.
set(DUSTAGG_X86_64_V3 AUTO CACHE STRING "compile for x86-64-v3: AUTO (if this machine has it), ON or OFF")
set_property(CACHE DUSTAGG_X86_64_V3 PROPERTY STRINGS AUTO ON OFF)
if(DUSTAGG_X86_64_V3 STREQUAL "AUTO")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
    check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"x86-64-v3\") ? 0 : 1; }" DUSTAGG_HOST_HAS_X86_64_V3)
    unset(CMAKE_REQUIRED_FLAGS)
  endif()
  set(dustagg_use_v3 ${DUSTAGG_HOST_HAS_X86_64_V3})
else()
  set(dustagg_use_v3 ${DUSTAGG_X86_64_V3})
endif()
# x86-64-v4 (AVX-512) on top, where the building machine has it: the same loops, the batch's
# with 512-bit vectors (8 contacts at once), 3-6% faster on one core and the same bits
# (docs/performance.md, sessions 7 and 8). OFF with -DDUSTAGG_X86_64_V4=OFF.
set(DUSTAGG_X86_64_V4 AUTO CACHE STRING "compile for x86-64-v4 where x86-64-v3 is used: AUTO (if this machine has it), ON or OFF")
set_property(CACHE DUSTAGG_X86_64_V4 PROPERTY STRINGS AUTO ON OFF)
set(dustagg_use_v4 OFF)
if(dustagg_use_v3)
  if(DUSTAGG_X86_64_V4 STREQUAL "AUTO")
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v4")
    check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"x86-64-v4\") ? 0 : 1; }" DUSTAGG_HOST_HAS_X86_64_V4)
    unset(CMAKE_REQUIRED_FLAGS)
    set(dustagg_use_v4 ${DUSTAGG_HOST_HAS_X86_64_V4})
  else()
    set(dustagg_use_v4 ${DUSTAGG_X86_64_V4})
  endif()
endif()
if(dustagg_use_v4)
  add_compile_options(-march=x86-64-v4)
elseif(dustagg_use_v3)
  add_compile_options(-march=x86-64-v3)
endif()
message(STATUS "dustagg: x86-64-v3 ${dustagg_use_v3} (DUSTAGG_X86_64_V3=${DUSTAGG_X86_64_V3}), "
               "x86-64-v4 ${dustagg_use_v4} (DUSTAGG_X86_64_V4=${DUSTAGG_X86_64_V4})")

# A separate build under AddressSanitizer and UndefinedBehaviorSanitizer (scripts/test.sh runs
# the tests in it too): any memory error or undefined behaviour aborts the test that hit it.
option(DUSTAGG_SANITIZE "build with -fsanitize=address,undefined" OFF)
if(DUSTAGG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)

# The demo's configuration, built into the binary (run/demo_config.hpp).
file(READ ${CMAKE_SOURCE_DIR}/examples/tensile.toml DUSTAGG_DEMO_TOML)
configure_file(src/dustagg/run/demo_config.hpp.in ${CMAKE_BINARY_DIR}/generated/dustagg/run/demo_config.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/examples/tensile.toml)

add_library(dustagg_core
  src/dustagg/core/thread_team.cpp
  src/dustagg/physics/material.cpp
  src/dustagg/physics/jkr.cpp
  src/dustagg/physics/contact_law.cpp
  src/dustagg/physics/strength_model.cpp
  src/dustagg/measure/power_law_fit.cpp
  src/dustagg/measure/structure.cpp
  src/dustagg/measure/vibration.cpp
  src/dustagg/measure/contact_network.cpp
  src/dustagg/box/periodic_box.cpp
  src/dustagg/neighbor/verlet_list.cpp
  src/dustagg/neighbor/spatial_order.cpp
  src/dustagg/engine/simulation.cpp
  src/dustagg/engine/contact_pass.cpp
  src/dustagg/measure/thermo.cpp
  src/dustagg/io/error.cpp
  src/dustagg/io/extxyz.cpp
  src/dustagg/io/lammps_data.cpp
  src/dustagg/io/gsd_file.cpp
  src/dustagg/io/trajectory.cpp
  src/dustagg/io/thermo_writer.cpp
  src/dustagg/io/table_writer.cpp
  src/dustagg/io/state_file.cpp
  src/dustagg/io/checkpoint.cpp
  src/dustagg/protocol/dynamics.cpp
  src/dustagg/protocol/compress.cpp
  src/dustagg/protocol/stretch.cpp
  src/dustagg/protocol/presets.cpp
  src/dustagg/run/config_schema.cpp
  src/dustagg/run/config_file.cpp
  src/dustagg/run/start.cpp
  src/dustagg/run/run_folder.cpp
  src/dustagg/run/run_report.cpp
  src/dustagg/run/pipeline.cpp
  src/dustagg/run/run_stages.cpp
  src/dustagg/sweep/sweep.cpp
  src/dustagg/state/particles.cpp
  src/dustagg/generate/small_cluster.cpp
  src/dustagg/generate/aggregate.cpp
  src/dustagg/generate/radius_distribution.cpp
)
target_include_directories(dustagg_core PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/src>
                                                $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
                                                $<INSTALL_INTERFACE:include>)
target_link_libraries(dustagg_core PUBLIC tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX Threads::Threads)
target_compile_definitions(dustagg_core PUBLIC DUSTAGG_VERSION="${PROJECT_VERSION}")

add_executable(dustagg
  src/dustagg/app/main.cpp
  src/dustagg/app/cmd_info.cpp
  src/dustagg/app/cmd_run.cpp
  src/dustagg/app/cmd_demo.cpp
  src/dustagg/app/material_options.cpp
  src/dustagg/app/output_file.cpp
  src/dustagg/app/cmd_model.cpp
  src/dustagg/app/cmd_generate.cpp
  src/dustagg/app/cmd_sweep.cpp
  src/dustagg/app/cmd_analyze.cpp
  src/dustagg/app/cmd_config.cpp
  src/dustagg/app/cmd_plot.cpp
  src/dustagg/app/cmd_convert.cpp
  src/dustagg/app/python_tool.cpp
)
target_link_libraries(dustagg PRIVATE dustagg_core CLI11::CLI11)
# The Python package: beside an installed binary (share/dustagg/python), or in the source tree
# for a binary of this build tree.
target_compile_definitions(dustagg PRIVATE DUSTAGG_SOURCE_DIR="${CMAKE_SOURCE_DIR}" DUSTAGG_BUILD_DIR="${CMAKE_BINARY_DIR}")

# dustagg_native, the engine for Python (pybind11, Debian's pybind11-dev and python3-dev):
# built where both are found; python/dustagg imports it when it is on the path.
find_package(Python3 COMPONENTS Interpreter Development QUIET)
find_package(pybind11 CONFIG QUIET)
option(DUSTAGG_PYTHON_MODULE "build the Python extension dustagg_native" ${pybind11_FOUND})
if(DUSTAGG_PYTHON_MODULE AND pybind11_FOUND AND Python3_FOUND)
  # Position-independent for the module; without semantic interposition, so that the
  # compiler still inlines across the library's own functions as it does without -fPIC.
  set_target_properties(dustagg_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(dustagg_core PRIVATE -fno-semantic-interposition)
  pybind11_add_module(dustagg_native python/bindings/native_module.cpp)
  target_link_libraries(dustagg_native PRIVATE dustagg_core)
  set_target_properties(dustagg_native PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  set(dustagg_native_built ON)
else()
  set(dustagg_native_built OFF)
endif()

# dustagg-lammps: LAMMPS with the pair style dustagg/wada (src/dustagg/lammps), built where
# Debian's liblammps-dev and MPI are found. Not under the sanitizers: liblammps and MPI are
# not built with them.
find_package(LAMMPS CONFIG QUIET)
set(dustagg_lammps_default OFF)
if(LAMMPS_FOUND AND NOT DUSTAGG_SANITIZE)
  set(dustagg_lammps_default ON)
endif()
option(DUSTAGG_LAMMPS "build dustagg-lammps, LAMMPS with the pair style dustagg/wada" ${dustagg_lammps_default})
if(DUSTAGG_LAMMPS)
  if(NOT LAMMPS_FOUND)
    message(FATAL_ERROR "DUSTAGG_LAMMPS is ON but LAMMPS was not found (apt-get install liblammps-dev)")
  endif()
  add_executable(dustagg-lammps
    src/dustagg/lammps/dustagg_lammps_main.cpp
    src/dustagg/lammps/register_styles.cpp
    src/dustagg/lammps/pair_dustagg_wada.cpp
    src/dustagg/lammps/fix_dustagg_contacts.cpp)
  # LAMMPS's headers include <fmt/format.h>, which Debian's liblammps-dev does not ship: the
  # shim declares the names they mention, where the LAMMPS found has no fmt headers of its own.
  get_target_property(lammps_include_dirs LAMMPS::lammps INTERFACE_INCLUDE_DIRECTORIES)
  set(lammps_has_fmt OFF)
  foreach(dir IN LISTS lammps_include_dirs)
    if(EXISTS "${dir}/fmt/format.h")
      set(lammps_has_fmt ON)
    endif()
  endforeach()
  if(NOT lammps_has_fmt)
    target_include_directories(dustagg-lammps SYSTEM PRIVATE src/dustagg/lammps/fmt_shim)
  endif()
  target_link_libraries(dustagg-lammps PRIVATE dustagg_core LAMMPS::lammps)
  set_target_properties(dustagg-lammps PROPERTIES UNITY_BUILD OFF)
  set(dustagg_lammps_built ON)
else()
  set(dustagg_lammps_built OFF)
endif()

# Benchmarks and tests are optional: built where Google Benchmark and GoogleTest are found.
find_package(benchmark QUIET)
option(DUSTAGG_BENCH "build the Google Benchmark cases" ${benchmark_FOUND})
if(DUSTAGG_BENCH)
  add_subdirectory(bench)
endif()

include(CTest)
find_package(GTest QUIET)
if(BUILD_TESTING AND GTest_FOUND)
  add_subdirectory(tests)
elseif(BUILD_TESTING)
  message(STATUS "dustagg: GoogleTest not found: no tests (apt-get install libgtest-dev)")
endif()

# cmake --install: the binary, the Python package (and its compiled module), the examples and
# docs, and the library with its headers and a CMake package (find_package(dustagg) ->
# dustagg::core) for other C++ projects.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS dustagg RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET dustagg-lammps)
  install(TARGETS dustagg-lammps RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY python/dustagg DESTINATION ${CMAKE_INSTALL_DATADIR}/dustagg/python FILES_MATCHING PATTERN "*.py")
if(TARGET dustagg_native)
  install(TARGETS dustagg_native LIBRARY DESTINATION ${CMAKE_INSTALL_DATADIR}/dustagg/python)
endif()
install(DIRECTORY examples DESTINATION ${CMAKE_INSTALL_DATADIR}/dustagg)
install(FILES README.md CHANGELOG.md docs/physics.md docs/config.md docs/validation.md docs/performance.md docs/lammps.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR} OPTIONAL)
set_target_properties(dustagg_core PROPERTIES EXPORT_NAME core)
install(TARGETS dustagg_core EXPORT dustaggTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY src/dustagg DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_BINARY_DIR}/generated/dustagg/run/demo_config.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dustagg/run)
install(EXPORT dustaggTargets NAMESPACE dustagg:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustagg)
configure_package_config_file(cmake/dustaggConfig.cmake.in ${CMAKE_BINARY_DIR}/dustaggConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustagg)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/dustaggConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/dustaggConfig.cmake ${CMAKE_BINARY_DIR}/dustaggConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dustagg)
