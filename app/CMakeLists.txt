# app: the kobuki-studio executable - the CLI (always) and the IDE main window (KS_BUILD_GUI).
add_library(ks_app_cli STATIC
  src/cli.cpp
  src/cli_args.cpp
  src/cli_run.cpp
  src/cli_grade.cpp
  src/cli_codegen.cpp
  src/cli_deploy.cpp
  src/cli_list.cpp
  src/gui_stub.cpp
)
add_library(ks::app_cli ALIAS ks_app_cli)
target_include_directories(ks_app_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(ks_app_cli PUBLIC cxx_std_20)
target_link_libraries(ks_app_cli PUBLIC ks::sim ks::codegen)
target_compile_definitions(ks_app_cli PRIVATE KS_VERSION="${PROJECT_VERSION}")
ks_set_warnings(ks_app_cli)

add_executable(kobuki-studio src/main.cpp)
target_link_libraries(kobuki-studio PRIVATE ks::app_cli)
set_target_properties(kobuki-studio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_dependencies(kobuki-studio ks_resources ks-sim-worker)
ks_set_warnings(kobuki-studio)
