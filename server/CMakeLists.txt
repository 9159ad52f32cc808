find_package(embree 3 REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

include(third_party/uwebsockets/uwebsockets.cmake)

# Everything but main(): the tests link the same code the executable runs.
file(GLOB_RECURSE BOLYAI_CORE_SOURCES CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/image/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/space/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/encode/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/stream/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/net/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/util/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp")
list(FILTER BOLYAI_CORE_SOURCES EXCLUDE REGEX "/app/main\\.cpp$")
add_library(bolyai_core STATIC ${BOLYAI_CORE_SOURCES})
target_include_directories(bolyai_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_options(bolyai_core PRIVATE -Wall -Wextra)
target_compile_definitions(bolyai_core PUBLIC GLM_FORCE_XYZW_ONLY)
target_link_libraries(bolyai_core PUBLIC
  embree glm::glm nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF CLI11::CLI11
  PkgConfig::TURBOJPEG PkgConfig::STB uwebsockets Threads::Threads mvec)

add_executable(bolyai app/main.cpp)
target_compile_options(bolyai PRIVATE -Wall -Wextra)
target_link_libraries(bolyai PRIVATE bolyai_core)
set_target_properties(bolyai PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
