cmake_minimum_required(VERSION 3.25)

# C is enabled because Debian's VTK 9.1 package only configures with it.
project(Tankside VERSION 0.1.0 DESCRIPTION "Operator station for vision-based underwater vehicles"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TANKSIDE_BUILD_TESTS "Build the test suite" ON)
option(TANKSIDE_BUILD_GUI "Build the Qt/VTK station" ON)
option(TANKSIDE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
if(DEFINED ENV{CI} AND "$ENV{CI}" STREQUAL "true")
  set(_tankside_werror_default ON)
else()
  set(_tankside_werror_default OFF)
endif()
option(TANKSIDE_WERROR "Treat compiler warnings as errors" ${_tankside_werror_default})
option(TANKSIDE_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(TANKSIDE_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)

# Compiler flags shared by every Tankside target (not by third-party code).
add_library(tankside_warnings INTERFACE)
target_compile_options(tankside_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual)
if(TANKSIDE_WERROR)
  target_compile_options(tankside_warnings INTERFACE -Werror)
endif()
if(TANKSIDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TANKSIDE_BUILD_FUZZERS)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    # Every target is instrumented for coverage-guided fuzzing; only the fuzz targets link
    # libFuzzer's driver (tests/fuzz).
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
  else()
    message(WARNING "TANKSIDE_BUILD_FUZZERS needs clang (CXX=clang++): no fuzz targets are built")
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(cppzmq REQUIRED)
find_package(Threads REQUIRED)
# Mission logs: protobuf messages in MCAP chunks compressed with zstd or lz4.
find_package(Protobuf 3.21 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

configure_file(core/include/tankside/core/version.h.in
               ${CMAKE_BINARY_DIR}/generated/tankside/core/version.h @ONLY)

add_subdirectory(core)
add_subdirectory(net)
if(TANKSIDE_BUILD_GUI)
  # Debian's VTK package expects MPI to be found before VTK itself.
  find_package(MPI COMPONENTS C)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Core Gui Widgets Test)
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel FiltersSources RenderingCore RenderingOpenGL2
    RenderingAnnotation RenderingFreeType InteractionStyle GUISupportQt
    ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2 FiltersHybrid)
  add_subdirectory(gui)
endif()

# Installation and the Debian package (after the programs it installs).
add_subdirectory(packaging)

if(TANKSIDE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
