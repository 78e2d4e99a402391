# sim/student_build: ks::student_build - THE one way student C is found, shimmed and compiled (simulator
# module, robot program, compile check). C++20, no Qt, no Box2D; only nav's headers.
add_library(ks_student_build STATIC
  src/build.cpp
  src/confine_linux.cpp
  src/compiler_output.cpp
  src/diagnostic.cpp
  src/flags.cpp
  src/include_shim.cpp
  src/process_posix.cpp
  src/submission.cpp
  src/toolchain.cpp
)
add_library(ks::student_build ALIAS ks_student_build)
set_target_properties(ks_student_build PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ks_student_build PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# nav's headers only (ks/student_flags.h holds the student rule and the myRIO flags); no nav code.
target_include_directories(ks_student_build PRIVATE $<TARGET_PROPERTY:ks_nav,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_features(ks_student_build PUBLIC cxx_std_20)
target_compile_definitions(ks_student_build PRIVATE KS_SOURCE_NAV_DIR="${PROJECT_SOURCE_DIR}/nav")
ks_set_warnings(ks_student_build)
