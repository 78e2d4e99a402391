# editor/ui/chart: the statechart diagram editor (ks::editor::ChartEditor), part of ks_editor_ui.
find_package(Qt6 6.4 REQUIRED COMPONENTS Svg)
# Graphviz's dot through libgvc (Debian libgraphviz-dev) for the automatic layout: a well-kept layered
# layout with clusters for superstates, rather than a hand-rolled one (chart_autolayout.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(KS_GVC REQUIRED IMPORTED_TARGET GLOBAL libgvc)
target_sources(ks_editor_ui PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/chart_autolayout.cpp
  ${CMAKE_CURRENT_LIST_DIR}/chart_autolayout.h
  ${CMAKE_CURRENT_LIST_DIR}/chart_editor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/chart_editor.h
  ${CMAKE_CURRENT_LIST_DIR}/chart_geometry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/chart_geometry.h
  ${CMAKE_CURRENT_LIST_DIR}/chart_scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/chart_scene.h)
target_include_directories(ks_editor_ui PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(ks_editor_ui PUBLIC ks::editor_document ks::codegen Qt6::Svg PRIVATE PkgConfig::KS_GVC)
