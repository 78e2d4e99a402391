# Kobuki Studio: options, module order, nothing else (see ../shared/design.md, "Build").
cmake_minimum_required(VERSION 3.25)
project(KobukiStudio VERSION 0.1.0 LANGUAGES C
        DESCRIPTION "Teaching IDE for Kobuki embedded-systems courses")

option(KS_BUILD_GUI "Build the Qt Widgets IDE (editor/ui, app GUI)" ON)
option(KS_BUILD_TESTS "Build the GoogleTest/QTest suites and benchmarks" ON)
option(KS_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer (no recover)" OFF)
option(KS_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(KS_BUILD_ARM "Cross-build the robot runtime for the myRIO (needs arm-linux-gnueabi-gcc)" ON)
option(KS_FUZZ "Build libFuzzer targets (needs clang as the C and C++ compiler)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(KsBuildHelpers)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

if(KS_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(nav)
if(CMAKE_CROSSCOMPILING)
  # The myrio preset: only the robot runtime is built for the ARM target.
  return()
endif()
enable_language(CXX)
add_subdirectory(sim)
add_subdirectory(editor)
add_subdirectory(deploy)
add_subdirectory(app)
add_subdirectory(resources)
include(KsInstall)
if(KS_BUILD_TESTS)
  add_subdirectory(tests)
endif()
