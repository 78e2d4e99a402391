# tests/app: the IDE's main flows under QT_QPA_PLATFORM=offscreen, and a screenshot check under Xvfb.
if(NOT KS_BUILD_GUI)
  return()
endif()
find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
find_package(QCustomPlot REQUIRED)   # test_plot_panel looks into the plot
ks_add_gtest(test_app_gui
  SOURCES gui_test_support.cpp test_workspace.cpp test_editor.cpp test_world_edit.cpp test_run_flow.cpp
          test_requirements.cpp test_chart_tab.cpp test_chart_document.cpp test_chart_flow.cpp test_documents.cpp
          test_play_clicks.cpp test_open_file.cpp test_window_fit.cpp test_first_steps.cpp test_grade_view.cpp
          test_plot_panel.cpp test_value_panels.cpp
          test_task_layouts.cpp test_console.cpp
          test_debug.cpp   # ---- debugging ----
          test_tests_panel.cpp   # ---- scenario tests ----
  LIBS ks::app_gui Qt6::Test QCustomPlot::QCustomPlot)

# The real window on a private X server: not blank, and the robot drawn where the simulation says.
add_test(NAME app_gui_screenshot_xvfb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/screenshot_test.sh $<TARGET_FILE:kobuki-studio>
                 ${PROJECT_BINARY_DIR}/app_gui_screenshot.png)
set_tests_properties(app_gui_screenshot_xvfb PROPERTIES TIMEOUT 90
                     ENVIRONMENT "KS_RESOURCES_DIR=${PROJECT_SOURCE_DIR}/resources")

# `kobuki-studio FILE` without a display: a clear message naming the headless command, exit 2.
add_test(NAME app_open_file_without_display
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/open_without_display_test.sh $<TARGET_FILE:kobuki-studio>
                 ${PROJECT_SOURCE_DIR}/resources/controllers/template.c)

# ---- deploy ---- the Deploy dock against a loopback sshd and the virtual Kobuki (own target).
if(TARGET ks_test_sshd)
  add_subdirectory(deploy)
endif()
