# One library for everything the stages share. Sources are found by folder, so
# adding a file pair needs no edit here.
file(GLOB_RECURSE GOUGE_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The code version in one generated file (rewritten only when it changes), not in a
# compile definition that every file would see: a new commit rebuilds one file.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/core/code_version.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/code_version.cpp @ONLY)
add_library(gouge_common STATIC ${GOUGE_COMMON_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/code_version.cpp)
target_include_directories(gouge_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CHOLMOD_INCLUDE_DIR})
target_compile_definitions(gouge_common PUBLIC CGAL_DISABLE_ROUNDING_MATH_CHECK)
target_link_libraries(gouge_common PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
                      tomlplusplus::tomlplusplus CLI11::CLI11 CGAL::CGAL
                      ${HDF5_C_LIBRARIES} ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} BLAS::BLAS
                      VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
target_include_directories(gouge_common PUBLIC ${HDF5_C_INCLUDE_DIRS})
# The AVX2 and AVX-512 kernels (core/simd_lanes.hpp) are chosen at run time, so only their
# own files may use those instructions; no FMA contraction, so their lanes round exactly as the SSE2 path's.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/contact/contact_batch_avx2.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/dem/leapfrog_avx2.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/pfv/cell_volume_batch_avx2.cpp
                            PROPERTIES COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
# The direct contact path loads bodies at any 8-byte boundary: whole 32-byte loads, which
# GCC's generic tuning would split in two halves and a merge.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/contact/contact_direct_avx2.cpp
                            PROPERTIES COMPILE_OPTIONS
                            "-mavx2;-ffp-contract=off;-mno-avx256-split-unaligned-load;-mno-avx256-split-unaligned-store")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/contact/contact_batch_avx512.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/pfv/cell_volume_batch_avx512.cpp
                            PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq;-ffp-contract=off")
# The pressure solve's own dense loops (small supernodes) need the vectorizer, which
# -O2 runs only on loops without a remainder; no -ffast-math, so the vector code
# performs each element's operations in the scalar order and gives the same bits.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/pfv/supernodal_solve.cpp
                            PROPERTIES COMPILE_OPTIONS "-O3")
