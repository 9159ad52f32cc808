find_package(embree 3 REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET GLOBAL libturbojpeg)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

include(third_party/uwebsockets/uwebsockets.cmake)

# One library per folder, declaring the folders it builds on (USES) and what else it links. A
# folder's headers are reachable only through its library's include root, a directory holding
# just a link to the folder (layers/<folder>/<folder>), which its library passes on to those that
# use it: so #include "net/..." in space/ does not compile, and the layers are checked by the build
# itself (tests/layers/ shows it failing). Data flows one way, as the folders are listed here.
function(bolyai_layer folder)
  cmake_parse_arguments(PARSE_ARGV 1 LAYER "" "" "USES;PUBLIC;PRIVATE")
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp")
  list(FILTER sources EXCLUDE REGEX "/app/main\\.cpp$")
  set(root "${CMAKE_BINARY_DIR}/layers/${folder}")
  file(MAKE_DIRECTORY "${root}")
  file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}/${folder}" "${root}/${folder}" SYMBOLIC)
  add_library(bolyai_${folder} STATIC ${sources})
  target_include_directories(bolyai_${folder} PUBLIC "${root}")
  target_compile_options(bolyai_${folder} PRIVATE -Wall -Wextra)
  list(TRANSFORM LAYER_USES PREPEND bolyai_)
  target_link_libraries(bolyai_${folder} PUBLIC ${LAYER_USES} ${LAYER_PUBLIC} PRIVATE ${LAYER_PRIVATE})
endfunction()

# mvec: glibc's vector maths, which loops GCC vectorises may call, in any folder.
bolyai_layer(util PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads mvec)
target_compile_definitions(bolyai_util PUBLIC GLM_FORCE_XYZW_ONLY)
bolyai_layer(image USES util PRIVATE PkgConfig::TURBOJPEG PkgConfig::STB)
bolyai_layer(scene USES image util PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF)
bolyai_layer(space USES scene util PUBLIC embree)
bolyai_layer(sim USES space util)
bolyai_layer(render USES image scene space util PRIVATE PkgConfig::STB)
bolyai_layer(encode USES image PRIVATE PkgConfig::TURBOJPEG)
bolyai_layer(stream USES encode image render scene space util)
bolyai_layer(net USES sim stream util PUBLIC uwebsockets)
bolyai_layer(bench USES encode image net render scene space stream util)
bolyai_layer(app USES bench image net render scene sim stream PUBLIC CLI11::CLI11)

# Everything but main(): the tests link the same code the executable runs.
add_library(bolyai_core INTERFACE)
target_link_libraries(bolyai_core INTERFACE bolyai_app)

add_executable(bolyai app/main.cpp)
target_compile_options(bolyai PRIVATE -Wall -Wextra)
target_link_libraries(bolyai PRIVATE bolyai_core)
set_target_properties(bolyai PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
