cmake_minimum_required(VERSION 3.22)
project(handar VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Repeated builds (several configurations, several checkouts) reuse object files.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
# The vision hot path is written as plain loops the compiler vectorises. Debug information
# is line tables only by default (-g1): stacks, perf and addr2line keep function, file and
# line, and a cold build takes about a quarter less time than with -g. For a debugger's
# variables configure with -DHANDAR_DEBUG_INFO=-g.
set(HANDAR_DEBUG_INFO "-g1" CACHE STRING "debug information of RelWithDebInfo builds")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 ${HANDAR_DEBUG_INFO} -ftree-vectorize -DNDEBUG")

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(benchmark REQUIRED)
find_package(GTest REQUIRED)

# OpenCV headers are third-party: keep their warnings out of ours.
include_directories(SYSTEM ${OpenCV_INCLUDE_DIRS})
include_directories(${CMAKE_SOURCE_DIR}/src)

add_subdirectory(src)
add_subdirectory(bench)
add_subdirectory(tools)

enable_testing()
add_subdirectory(tests)
