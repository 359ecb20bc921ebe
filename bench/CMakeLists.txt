find_package(benchmark REQUIRED)
# Every bench/<file>_bench.cpp becomes a Google Benchmark executable (not run by ctest).
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pebsim_simulation benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE PEBSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             PEBSIM_BENCH_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/cache")
endforeach()
