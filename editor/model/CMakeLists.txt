# editor/model: ks::editor_model - statechart document, undo commands, file I/O, validation (Qt Core/Gui).
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui)
add_library(ks_editor_model STATIC
  src/chart.cpp
  src/chart_diagnostic.cpp
  src/chart_document.cpp
  src/chart_file.cpp
  src/chart_layout.cpp
  src/chart_validation.cpp
  include/ks/editor/chart_document.h
)
add_library(ks::editor_model ALIAS ks_editor_model)
set_target_properties(ks_editor_model PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON)
target_compile_features(ks_editor_model PUBLIC cxx_std_20)
target_include_directories(ks_editor_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Qt Gui only for QUndoStack (it moved from Widgets to Gui in Qt 6).
target_link_libraries(ks_editor_model PUBLIC Qt6::Core Qt6::Gui)
ks_set_warnings(ks_editor_model)
