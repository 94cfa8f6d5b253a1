add_executable(dustagg_tests
  unit/test_material.cpp
  unit/test_jkr.cpp
  unit/test_collision.cpp
  unit/test_mix.cpp
  unit/test_unequal_pairs.cpp
  unit/test_tangential.cpp
  unit/test_vibration.cpp
  unit/test_conservation.cpp
  unit/test_invariance.cpp
  unit/test_box_neighbors.cpp
  unit/test_spatial_order.cpp
  unit/test_io.cpp
  unit/test_cli.cpp
  unit/test_strength_model.cpp
  unit/test_model_cli.cpp
  unit/test_generate.cpp
  unit/test_state.cpp
  unit/test_step_timings.cpp
  unit/test_thread_team.cpp
  unit/test_compress.cpp
  unit/test_stretch.cpp
  unit/test_sweep.cpp
  unit/test_structure.cpp
  unit/test_contact_step.cpp
  unit/test_resume.cpp
  unit/test_boundary_work.cpp
  unit/test_fuzz_regressions.cpp
  unit/test_config_schema.cpp
  unit/test_run_folder.cpp
)
target_include_directories(dustagg_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dustagg_tests PRIVATE dustagg_core GTest::gtest_main)
target_compile_definitions(dustagg_tests PRIVATE DUSTAGG_BINARY="$<TARGET_FILE:dustagg>" DUSTAGG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(dustagg_tests dustagg)
include(GoogleTest)
# A hung test fails in minutes, not at CTest's 25-minute default (the slowest takes about a
# minute under the sanitizers on a 2-core machine).
gtest_discover_tests(dustagg_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The batch's lane loops must vectorise: a loop that GCC leaves scalar gives the same bits, so
# no other test sees it, but the contact pass runs about twice as slow. The test compiles each
# entry point alone with the build's own flags and checks GCC's report of what it vectorised
# and what it missed. Optimised GCC builds for x86-64-v3 or v4 only: the sanitizers change what
# vectorises, and without AVX's blends GCC vectorises no version of the batch.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$" AND NOT DUSTAGG_SANITIZE
   AND dustagg_use_v3)
  string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
  separate_arguments(batch_probe_flags UNIX_COMMAND "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}}")
  get_directory_property(batch_probe_options COMPILE_OPTIONS)
  add_test(NAME Build.BatchLaneLoopsVectorise
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vectorization/check_batch_vectorised.sh ${CMAKE_CXX_COMPILER}
                   ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/vectorization
                   ${batch_probe_flags} ${batch_probe_options} ${CMAKE_CXX20_EXTENSION_COMPILE_OPTION})
endif()

# Setup in a copied checkout (scripts/lib/cmake_cache.sh).
add_test(NAME Scripts.CopiedCheckoutIsConfiguredAgain COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/copied_checkout.sh ${CMAKE_SOURCE_DIR})

# The Python module (python/dustagg) against the binary, with Debian's interpreter.
find_program(DEBIAN_PYTHON3 /usr/bin/python3)
if(DEBIAN_PYTHON3)
  add_test(NAME Python.Module COMMAND ${DEBIAN_PYTHON3} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/python -v)
  set_tests_properties(Python.Module PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_SOURCE_DIR}/python:${CMAKE_BINARY_DIR}/python;DUSTAGG_BINARY=$<TARGET_FILE:dustagg>;MPLBACKEND=Agg;DUSTAGG_NATIVE_BUILT=${dustagg_native_built}")
endif()

# cmake --install, the installed binary's plots and Python module, and a project that links
# the installed library (tests/install/check_install.sh). Not for a sanitizer build, whose
# library needs the sanitizer runtime in every program that links it, nor for a build without
# the Python extension, which the installation carries.
if(dustagg_native_built AND NOT DUSTAGG_SANITIZE)
  add_test(NAME Install.BinaryPythonAndPackage COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(Install.BinaryPythonAndPackage PROPERTIES TIMEOUT 900)
endif()

# Each study's analysis gives the tables committed beside it (tests/studies/check_analyses.sh).
if(DEBIAN_PYTHON3)
  add_test(NAME Studies.AnalysesGiveTheirCommittedTables COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/studies/check_analyses.sh ${DEBIAN_PYTHON3} ${CMAKE_SOURCE_DIR})
  set_tests_properties(Studies.AnalysesGiveTheirCommittedTables PROPERTIES ENVIRONMENT "MPLBACKEND=Agg")
endif()

# pair_style dustagg/wada through LAMMPS on 1, 2 and 4 MPI ranks (tests/lammps): where
# dustagg-lammps is built (Debian's liblammps-dev).
if(dustagg_lammps_built AND DEBIAN_PYTHON3)
  find_program(DUSTAGG_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
  add_test(NAME Lammps.PairStyle COMMAND ${DEBIAN_PYTHON3} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/lammps -v)
  set_tests_properties(Lammps.PairStyle PROPERTIES TIMEOUT 900 ENVIRONMENT
    "DUSTAGG_LAMMPS=$<TARGET_FILE:dustagg-lammps>;DUSTAGG_BINARY=$<TARGET_FILE:dustagg>;MPIEXEC=${DUSTAGG_MPIEXEC}")
endif()
