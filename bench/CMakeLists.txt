# Benchmark programs print their figures (docs/performance.md); ctest never runs them.
# bench/<name>.cpp -> build/bin/bench-<name>; bench_scene.cpp, the checkpoint-or-packing
# loader they share, is a library of its own. bench/yade/ holds the YADE side of the
# comparisons (scripts run with yade, not built).
add_library(gouge_bench_scene STATIC bench_scene.cpp)
target_link_libraries(gouge_bench_scene PUBLIC gouge_test_support)
target_include_directories(gouge_bench_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gouge_bench_scene PRIVATE GOUGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

file(GLOB GOUGE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM GOUGE_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_scene.cpp)
foreach(src ${GOUGE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench-${name} ${src})
  target_link_libraries(bench-${name} PRIVATE gouge_bench_scene)
  target_compile_definitions(bench-${name} PRIVATE GOUGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             GOUGE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
endforeach()
