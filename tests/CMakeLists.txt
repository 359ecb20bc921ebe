find_package(GTest REQUIRED)
include(GoogleTest)

set(pebsim_test_tmp ${CMAKE_BINARY_DIR}/test-tmp)
file(MAKE_DIRECTORY ${pebsim_test_tmp})

# One helper adds a test executable: pebsim_test(<name> <source> <libraries...>).
function(pebsim_test name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE PEBSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             PEBSIM_BINARY="$<TARGET_FILE:pebsim>")
  # Scratch files go below the build folder (TMPDIR), so that two build folders testing at once
  # (worktrees, a sanitized build beside the plain one) never share them. OpenMP threads wait
  # passively, as pebsim's own (src/core/openmp_wait.hpp): ctest -j2 runs two tests on 2 cores,
  # and a test's spinning threads would burn the core the other test needs.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${name}"
                       ENVIRONMENT "TMPDIR=${pebsim_test_tmp}" ENVIRONMENT_MODIFICATION
                       "OMP_WAIT_POLICY=set:PASSIVE")
endfunction()

# Every tests/<dir>/<file>_test.cpp becomes a test executable linked to the whole library.
file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  pebsim_test(${name} ${source} pebsim_simulation)
  add_dependencies(${name} pebsim)
endforeach()
