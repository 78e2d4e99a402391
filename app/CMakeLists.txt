# app: the kobuki-studio executable - the CLI (always) and the IDE main window (KS_BUILD_GUI).
if(KS_BUILD_GUI)
  # The IDE window: a library so tests link everything but main (tests/app).
  find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets PrintSupport Concurrent)
  find_package(QCustomPlot REQUIRED)   # the Plots panel (libqcustomplot-dev, Qt 6 build)
  add_library(ks_app_gui STATIC
    src/gui/console_panel.cpp
    src/gui/diagnostics_panel.cpp
    src/gui/document_file.cpp
    src/gui/gui_main.cpp
    src/gui/main_window.cpp
    src/gui/main_window_files.cpp
    src/gui/main_window_run.cpp
    src/gui/main_window_grade.cpp
    src/gui/main_window_tests.cpp
    src/gui/tests_panel.cpp
    src/gui/main_window_chart.cpp
    src/gui/plot_panel.cpp
    src/gui/requirements_panel.cpp
    src/gui/run_controller.cpp
    src/gui/sensor_panel.cpp
    src/gui/fitted_columns.cpp
    src/gui/sim_view.cpp
    src/gui/workspace.cpp
    src/gui/task_layouts.cpp
    src/gui/window_fit.cpp
    src/gui/elided_label.cpp
    src/gui/guide_window.cpp
    src/gui/world_document.cpp
    src/gui/world_edit_tool.cpp
    # ---- debugging ----
    src/gui/breakpoint_panel.cpp
    src/gui/debug_controller.cpp
    src/gui/debug_panel.cpp
    src/gui/main_window_debug.cpp
    src/gui/timeline_widget.cpp
    # ---- deploy ----
    src/gui/deploy_panel.cpp
    src/gui/deploy_panel_actions.cpp
    src/gui/main_window_deploy.cpp
    # ---- robot log ----
    src/gui/main_window_robotlog.cpp
    src/gui/robot_log_view.cpp
    src/gui/virtual_kobuki_run.cpp
  )
  add_library(ks::app_gui ALIAS ks_app_gui)
  # ---- debugging ---- source breakpoints through ks::sim::debug::GdbSession (gdb/MI, Linux)
  target_sources(ks_app_gui PRIVATE src/gui/source_debugger.cpp)
  set_target_properties(ks_app_gui PROPERTIES AUTOMOC ON)
  target_include_directories(ks_app_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(ks_app_gui PUBLIC cxx_std_20)
  target_link_libraries(ks_app_gui PUBLIC ks::sim ks::editor_ui Qt6::Widgets Qt6::Concurrent)
  target_link_libraries(ks_app_gui PRIVATE QCustomPlot::QCustomPlot)
  target_link_libraries(ks_app_gui PUBLIC ks::deploy ks::virtual_kobuki)   # ---- deploy ----
  target_compile_definitions(ks_app_gui PRIVATE KS_VERSION="${PROJECT_VERSION}")
  # Help -> Student guide in a build tree (an installed IDE finds <prefix>/share/doc/kobuki-studio).
  set_source_files_properties(src/gui/guide_window.cpp PROPERTIES
    COMPILE_DEFINITIONS KS_SOURCE_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
  ks_set_warnings(ks_app_gui)
  set(ks_gui_entry)
else()
  set(ks_gui_entry src/gui_stub.cpp)
endif()

add_library(ks_app_cli STATIC
  src/cli.cpp
  src/cli_args.cpp
  src/cli_build_robot.cpp
  src/cli_run.cpp
  src/cli_format.cpp
  src/cli_replay.cpp
  src/cli_controller.cpp
  src/cli_grade.cpp
  src/cli_test.cpp
  src/cli_codegen.cpp
  src/cli_list.cpp
  src/cli_virtual_kobuki.cpp
  ${ks_gui_entry}
)
add_library(ks::app_cli ALIAS ks_app_cli)
target_include_directories(ks_app_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(ks_app_cli PUBLIC cxx_std_20)
target_link_libraries(ks_app_cli PUBLIC ks::sim ks::codegen ks::virtual_kobuki)
# deploy needs libssh through ks::deploy (KS_BUILD_DEPLOY); the grader build has a stub (build-robot is in both).
if(KS_BUILD_DEPLOY)
  target_sources(ks_app_cli PRIVATE src/cli_deploy.cpp)
  target_link_libraries(ks_app_cli PUBLIC ks::deploy)
else()
  target_sources(ks_app_cli PRIVATE src/cli_deploy_stub.cpp)
endif()
if(KS_BUILD_GUI)
  target_link_libraries(ks_app_cli PUBLIC ks::app_gui)   # runGui()/guiAvailable() live there
endif()
target_compile_definitions(ks_app_cli PRIVATE KS_VERSION="${PROJECT_VERSION}")
ks_set_warnings(ks_app_cli)

add_executable(kobuki-studio src/main.cpp)
target_link_libraries(kobuki-studio PRIVATE ks::app_cli)
set_target_properties(kobuki-studio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_dependencies(kobuki-studio ks_resources ks-sim-worker)
ks_set_warnings(kobuki-studio)
