# tests/editor: the chart model and file format, code generation (golden files, both compilers,
# behaviour equal to the hand-written template), import, and the chart editor widgets (GUI builds).
ks_add_gtest(ks_editor_model_test
  SOURCES chart_model_test.cpp chart_file_test.cpp
  LIBS ks::editor_document)

# The bundled template and the C generated from its chart, linked side by side under two names.
add_library(ks_test_template_ref OBJECT ${PROJECT_SOURCE_DIR}/resources/controllers/template.c)
target_compile_definitions(ks_test_template_ref PRIVATE KobukiNavigationStatechart=ks_ref_template)
add_library(ks_test_template_gen OBJECT golden/template.c)
target_compile_definitions(ks_test_template_gen PRIVATE KobukiNavigationStatechart=ks_gen_template)
add_library(ks_test_pause_resume_gen OBJECT golden/pause_resume.c)
target_compile_definitions(ks_test_pause_resume_gen PRIVATE KobukiNavigationStatechart=ks_gen_pause_resume)
foreach(t ks_test_template_ref ks_test_template_gen ks_test_pause_resume_gen)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/nav/include)
  set_target_properties(${t} PROPERTIES C_STANDARD 99)
  ks_set_warnings(${t})
endforeach()

ks_add_gtest(ks_codegen_test
  SOURCES codegen_test.cpp template_equivalence_test.cpp import_test.cpp generated_behaviour_test.cpp
          cli_codegen_test.cpp
          $<TARGET_OBJECTS:ks_test_template_ref> $<TARGET_OBJECTS:ks_test_template_gen>
          $<TARGET_OBJECTS:ks_test_pause_resume_gen>
  LIBS ks::codegen ks::editor_document)
target_compile_definitions(ks_codegen_test PRIVATE
  KS_TEST_ARM_CC="arm-linux-gnueabi-gcc" KS_TEST_HOST_CC="gcc"
  KS_TEST_STUDIO_BIN="$<TARGET_FILE:kobuki-studio>")
add_dependencies(ks_codegen_test kobuki-studio)
target_include_directories(ks_codegen_test PRIVATE ${PROJECT_SOURCE_DIR}/nav/include)

if(KS_BUILD_GUI AND TARGET ks_editor_ui AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/chart_editor_test.cpp)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
  ks_add_gtest(ks_chart_editor_test
    SOURCES chart_editor_test.cpp
    LIBS ks::editor_ui Qt6::Test)
  # The Graphviz auto layout and the readable diagram (labels, fit, tooltips).
  ks_add_gtest(ks_chart_layout_test
    SOURCES chart_autolayout_test.cpp
    LIBS ks::editor_ui Qt6::Test)
endif()

# The proof of the C import: corpus controllers vs the C of their charts over the navigation suite.
ks_add_gtest(ks_import_equivalence_test
  SOURCES import_equivalence_test.cpp
  LIBS ks::codegen ks::sim)
add_dependencies(ks_import_equivalence_test ks-sim-worker)
