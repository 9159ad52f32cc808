cmake_minimum_required(VERSION 3.25)
project(bolyai LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The renderer's inner loops rely on auto-vectorisation: -fno-math-errno lets GCC vectorise sqrt,
# -fno-trapping-math lets it compute both sides of a select (we never trap on float exceptions),
# and -fopenmp-simd makes `#pragma omp simd` loops vectorise (no OpenMP runtime is involved).
# BOLYAI_MARCH=x86-64-v3 (AVX2) for a build callgrind can run: valgrind has no AVX-512.
set(BOLYAI_MARCH "native" CACHE STRING "Target CPU for -march= (empty: the compiler's default)")
add_compile_options(-fno-math-errno -fno-trapping-math -fopenmp-simd)
if(BOLYAI_MARCH)
  add_compile_options(-march=${BOLYAI_MARCH})
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE "-O3 -DNDEBUG")

add_subdirectory(server)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
