# libFuzzer targets (`make fuzz`): a build of its own with clang, libFuzzer, AddressSanitizer and
# UndefinedBehaviorSanitizer, compiling only the server sources each target needs, the very files
# bolyai_core is built from.
cmake_minimum_required(VERSION 3.25)
project(bolyai_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++-14 "
                      "(scripts/install-deps.sh --fuzz installs it)")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(embree 3 REQUIRED)  # headers only: protocol.h reaches space/body.h through sim/input.h
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

set(SERVER "${CMAKE_CURRENT_SOURCE_DIR}/../../server")
# Every UB report is a crash, so that the fuzzer stops at it and keeps the input.
set(SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all)
add_compile_options(-g -O1 -fno-omit-frame-pointer ${SANITIZERS})
add_link_options(${SANITIZERS})

# tinyobjloader from its header (as float, like the tinyobjloader::tinyobjloader that bolyai_core
# links), instrumented like our code.
add_library(fuzz_tinyobjloader STATIC tinyobjloader.cpp)
target_compile_options(fuzz_tinyobjloader PRIVATE -fsanitize=fuzzer-no-link)

function(bolyai_fuzz_target name)
  add_executable(fuzz_${name} ${name}_fuzz.cpp fuzz_files.cpp ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE "${SERVER}")
  target_compile_definitions(fuzz_${name} PRIVATE GLM_FORCE_XYZW_ONLY)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE embree glm::glm nlohmann_json::nlohmann_json Threads::Threads)
endfunction()

bolyai_fuzz_target(scene_load
  ${SERVER}/scene/load.cpp ${SERVER}/scene/scene_nodes.cpp ${SERVER}/scene/mesh.cpp ${SERVER}/scene/obj.cpp ${SERVER}/scene/gltf.cpp ${SERVER}/image/image.cpp ${SERVER}/image/procedural.cpp
  ${SERVER}/util/thread_pool.cpp)
target_link_libraries(fuzz_scene_load PRIVATE fuzz_tinyobjloader PkgConfig::TURBOJPEG PkgConfig::STB TinyGLTF::TinyGLTF)

bolyai_fuzz_target(obj_mtl ${SERVER}/scene/mesh.cpp ${SERVER}/scene/obj.cpp)
target_link_libraries(fuzz_obj_mtl PRIVATE fuzz_tinyobjloader)

bolyai_fuzz_target(thesis_import ${SERVER}/scene/thesis_files.cpp)

bolyai_fuzz_target(protocol ${SERVER}/net/protocol.cpp)
