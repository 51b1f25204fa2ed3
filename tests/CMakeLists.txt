# One GoogleTest program per folder (tests/<dir>/<thing>_test.cpp -> test_<dir>), so a
# broken test in one area does not stop the others from building.
include(GoogleTest)

# tests/support: helpers several test folders share (packings, stage runner), one library.
file(GLOB GOUGE_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(gouge_test_support STATIC ${GOUGE_TEST_SUPPORT_SOURCES})
target_link_libraries(gouge_test_support PUBLIC gouge_common)
target_include_directories(gouge_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(gouge_test_support PRIVATE GOUGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
file(GLOB GOUGE_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${GOUGE_TEST_DIRS})
  get_filename_component(name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND NOT name STREQUAL "support")
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    foreach(src ${sources})
      if(NOT src MATCHES "_test\\.cpp$")
        message(FATAL_ERROR "${src}: a test file is named <thing>_test.cpp")
      endif()
    endforeach()
    if(sources)
      add_executable(test_${name} ${sources})
      target_link_libraries(test_${name} PRIVATE gouge_test_support GTest::gtest GTest::gtest_main)
      target_compile_definitions(test_${name} PRIVATE
        GOUGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" GOUGE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
      # One OpenMP thread per test unless a test sets its own: ctest runs tests side by
      # side, and oversubscribed OpenMP threads spin and crawl.
      gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60
                           PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=1")
    endif()
  endif()
endforeach()

# tests/robustness: bad input and faults (issue 28, docs/robustness.md), a script that runs
# the programs as a user would; every case under a timeout. Debian's python3 has h5py.
foreach(part bad faults)
  add_test(NAME robustness_${part}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/robustness/robustness_test.py
                   --bin ${CMAKE_BINARY_DIR}/bin --source ${CMAKE_SOURCE_DIR} --only ${part})
  set_tests_properties(robustness_${part} PROPERTIES TIMEOUT 400)
endforeach()

# gouge-sweep (tests/sweep, Python 3 unittest): the spec and its DAG, the local engine, and
# a single-node Slurm the test starts and stops itself. Debian's python3 (h5py, tomllib).
foreach(t spec local slurm)
  add_test(NAME Sweep.${t} COMMAND /usr/bin/python3 -B ${CMAKE_CURRENT_SOURCE_DIR}/sweep/${t}_test.py)
  set_tests_properties(Sweep.${t} PROPERTIES TIMEOUT 900 ENVIRONMENT
    "GOUGE_BIN_DIR=${CMAKE_BINARY_DIR}/bin;GOUGE_SOURCE_DIR=${CMAKE_SOURCE_DIR};OMP_NUM_THREADS=1;OPENBLAS_NUM_THREADS=1")
endforeach()
