# editor/ui/code: the QScintilla C editor (course API completion, compiler markers, find/replace).
target_sources(ks_editor_ui PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/code_editor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/code_editor.h
  ${CMAKE_CURRENT_LIST_DIR}/course_api.cpp
  ${CMAKE_CURRENT_LIST_DIR}/course_api.h
  ${CMAKE_CURRENT_LIST_DIR}/find_bar.cpp
  ${CMAKE_CURRENT_LIST_DIR}/find_bar.h
)
