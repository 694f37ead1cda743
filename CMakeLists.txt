cmake_minimum_required(VERSION 3.25)
project(riemesh VERSION 0.1.0 DESCRIPTION "Geodesic / Riemannian meshing for 2D domains and images" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RIEMESH_TESTS "Build the GoogleTest suites" ON)
option(RIEMESH_BENCH "Build the Google Benchmark programs" ON)
option(RIEMESH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RIEMESH_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(RIEMESH_PYTHON "Build the Python module (pybind11, /usr/bin/python3) when found" ON)

include(GNUInstallDirs)
include(tools/cmake/riemesh_library.cmake)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

if(RIEMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RIEMESH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RIEMESH_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own targets only (third-party headers are included as SYSTEM by their packages).
add_library(riemesh_warnings INTERFACE)
target_compile_options(riemesh_warnings INTERFACE -Wall -Wextra -Wpedantic)
add_library(riemesh::warnings ALIAS riemesh_warnings)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(CGAL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)

add_subdirectory(core)
add_subdirectory(fastmarch)
add_subdirectory(refine)
add_subdirectory(imaging)
add_subdirectory(tools)

if(RIEMESH_FUZZ AND NOT RIEMESH_TESTS)
  add_subdirectory(tests/fuzz)
endif()
if(RIEMESH_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(samples)

# Installation: headers, the four libraries and the codecs plugin, the riemesh binary, the Python
# module (tools/python) and a CMake package, so that an outside project can do
#   find_package(riemesh CONFIG REQUIRED)  ...  target_link_libraries(app PRIVATE riemesh::refine)
include(CMakePackageConfigHelpers)
set(RIEMESH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/riemesh)
install(EXPORT riemeshTargets NAMESPACE riemesh:: DESTINATION ${RIEMESH_CMAKE_DIR} COMPONENT development)
configure_package_config_file(tools/cmake/riemeshConfig.cmake.in ${PROJECT_BINARY_DIR}/riemeshConfig.cmake
                              INSTALL_DESTINATION ${RIEMESH_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/riemeshConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/riemeshConfig.cmake ${PROJECT_BINARY_DIR}/riemeshConfigVersion.cmake
        DESTINATION ${RIEMESH_CMAKE_DIR} COMPONENT development)
