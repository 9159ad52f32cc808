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

# Tests that start `bolyai serve` (and nginx) as processes of their own and speak to them over
# real sockets, with their helpers (test servers, raw connections, scripted viewers) in a library.
add_library(bolyai_test_support STATIC
  integration/support/raw_connection.cpp integration/support/scripted_viewer.cpp integration/support/test_server.cpp)
target_include_directories(bolyai_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/integration")
target_compile_options(bolyai_test_support PRIVATE -Wall -Wextra)
target_compile_definitions(bolyai_test_support PUBLIC
  BOLYAI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BOLYAI_BINARY="$<TARGET_FILE:bolyai>")
target_link_libraries(bolyai_test_support PUBLIC bolyai_core)

file(GLOB BOLYAI_INTEGRATION_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/integration/*_test.cpp")
add_executable(bolyai_integration_tests ${BOLYAI_INTEGRATION_TESTS})
target_compile_options(bolyai_integration_tests PRIVATE -Wall -Wextra)
target_link_libraries(bolyai_integration_tests PRIVATE bolyai_test_support GTest::gtest GTest::gtest_main)
add_dependencies(bolyai_integration_tests bolyai)
gtest_discover_tests(bolyai_integration_tests WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
