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
target_link_libraries(bolyai_test_support PUBLIC bolyai_core PkgConfig::TURBOJPEG)

file(GLOB BOLYAI_INTEGRATION_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/integration/*_test.cpp")
add_executable(bolyai_integration_tests ${BOLYAI_INTEGRATION_TESTS})
target_compile_options(bolyai_integration_tests PRIVATE -Wall -Wextra)
target_link_libraries(bolyai_integration_tests PRIVATE bolyai_test_support GTest::gtest GTest::gtest_main)
add_dependencies(bolyai_integration_tests bolyai)
gtest_discover_tests(bolyai_integration_tests WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The layers (server/CMakeLists.txt) as the build sees them: a file in space/ that includes a
# header of render/ does not compile, and one that includes a header of scene/, which space builds
# on, does. Each is compiled as part of the build's own tree, the way space/ itself is.
foreach(probe space_includes_render space_includes_scene render_includes_net)
  add_library(layer_${probe} OBJECT EXCLUDE_FROM_ALL "${CMAKE_CURRENT_SOURCE_DIR}/layers/${probe}.cpp")
endforeach()
target_link_libraries(layer_space_includes_render PRIVATE bolyai_space)
target_link_libraries(layer_space_includes_scene PRIVATE bolyai_space)
target_link_libraries(layer_render_includes_net PRIVATE bolyai_render)
add_test(NAME Layers.SpaceCannotIncludeRender COMMAND "${CMAKE_COMMAND}" --build "${CMAKE_BINARY_DIR}" --target layer_space_includes_render)
set_tests_properties(Layers.SpaceCannotIncludeRender PROPERTIES PASS_REGULAR_EXPRESSION "render/renderer.h: No such file")
add_test(NAME Layers.RenderCannotIncludeNet COMMAND "${CMAKE_COMMAND}" --build "${CMAKE_BINARY_DIR}" --target layer_render_includes_net)
set_tests_properties(Layers.RenderCannotIncludeNet PROPERTIES PASS_REGULAR_EXPRESSION "net/protocol.h: No such file")
add_test(NAME Layers.SpaceMayIncludeScene COMMAND "${CMAKE_COMMAND}" --build "${CMAKE_BINARY_DIR}" --target layer_space_includes_scene)
# One build at a time in the build tree.
set_tests_properties(Layers.SpaceCannotIncludeRender Layers.RenderCannotIncludeNet Layers.SpaceMayIncludeScene
  PROPERTIES RESOURCE_LOCK build_tree)
