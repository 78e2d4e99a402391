# nav: the course's C contract and the robot runtime (C99, libc only; also builds standalone for ARM).
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(KobukiNav LANGUAGES C)
  list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/../cmake)
  include(KsBuildHelpers)
endif()

add_library(ks_nav STATIC
  src/drive.c
  src/odometry.c
  src/loop.c
)
add_library(ks::nav ALIAS ks_nav)
target_include_directories(ks_nav PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(ks_nav PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                        POSITION_INDEPENDENT_CODE ON)
ks_set_warnings(ks_nav)
if(NOT MSVC)
  target_link_libraries(ks_nav PUBLIC m)
endif()
