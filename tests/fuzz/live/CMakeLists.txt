# The live fuzzer and the soak (tests/fuzz/README.md): clients of a running `bolyai serve`, built
# on their own (make fuzz-live, make soak) beside the server they test. They share the protocol's
# own code for frame headers, and are instrumented too, so that a bug of theirs is not taken for
# one of the server's.
cmake_minimum_required(VERSION 3.25)
project(bolyai_live LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_package(embree 3 REQUIRED)  # headers only: protocol.h reaches space/body.h through sim/input.h
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

set(SERVER "${CMAKE_CURRENT_SOURCE_DIR}/../../../server")
set(SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all)
add_compile_options(-Wall -Wextra -fno-omit-frame-pointer ${SANITIZERS})
add_link_options(${SANITIZERS})

add_library(bolyai_live STATIC connection.cpp server_under_test.cpp well_behaved_viewer.cpp messages.cpp
  ${SERVER}/net/protocol.cpp)
target_include_directories(bolyai_live PUBLIC "${SERVER}" "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(bolyai_live PUBLIC GLM_FORCE_XYZW_ONLY PRIVATE BOLYAI_LIVE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bolyai_live PUBLIC embree glm::glm nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(bolyai_live_fuzz live_fuzz.cpp)
target_link_libraries(bolyai_live_fuzz PRIVATE bolyai_live)

add_executable(bolyai_soak soak.cpp)
target_link_libraries(bolyai_soak PRIVATE bolyai_live)
