find_package(GTest REQUIRED)

file(GLOB BOLYAI_UNIT_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp")
add_executable(bolyai_unit_tests ${BOLYAI_UNIT_TESTS})
target_compile_options(bolyai_unit_tests PRIVATE -Wall -Wextra)
target_compile_definitions(bolyai_unit_tests PRIVATE
  BOLYAI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BOLYAI_BINARY="$<TARGET_FILE:bolyai>")
target_link_libraries(bolyai_unit_tests PRIVATE bolyai_core GTest::gtest GTest::gtest_main)
add_dependencies(bolyai_unit_tests bolyai)
include(GoogleTest)
# A test that hangs (a ray asked the same question forever once) fails in minutes, not in
# ctest's default of 25; the slowest take under a minute on two cores.
gtest_discover_tests(bolyai_unit_tests WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
