# deploy: toolchains, cross build for the myRIO, libssh sessions, upload and remote run/stop/log (Qt Core).
find_package(Qt6 6.4 REQUIRED COMPONENTS Core)
find_package(libssh 0.10 CONFIG REQUIRED)
if(NOT TARGET ssh)
  message(FATAL_ERROR "libssh was found but its CMake target 'ssh' is missing (install libssh-dev 0.10)")
endif()

add_library(ks_deploy STATIC
  src/status.cpp
  src/toolchain.cpp
  src/robot_build.cpp
  src/secret_store.cpp
  src/known_hosts.cpp
  src/ssh_keys.cpp
  src/ssh_session.cpp
  src/deployer.cpp
)
add_library(ks::deploy ALIAS ks_deploy)
target_include_directories(ks_deploy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(ks_deploy PUBLIC cxx_std_20)
# Only nav's headers (the robot runtime's sources are compiled for ARM at run time, never linked here).
target_include_directories(ks_deploy PRIVATE ${PROJECT_SOURCE_DIR}/nav/include)
target_link_libraries(ks_deploy PUBLIC Qt6::Core PRIVATE ssh)
target_compile_definitions(ks_deploy PRIVATE KS_NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}/nav")
set_target_properties(ks_deploy PROPERTIES AUTOMOC OFF)
ks_set_warnings(ks_deploy)

# An installed kobuki-studio finds the robot runtime's sources in share/kobuki-studio/nav.
include(GNUInstallDirs)
foreach(sub include src port/myrio compat)
  if(EXISTS ${PROJECT_SOURCE_DIR}/nav/${sub})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/nav/${sub}/
            DESTINATION ${CMAKE_INSTALL_DATADIR}/kobuki-studio/nav/${sub})
  endif()
endforeach()
