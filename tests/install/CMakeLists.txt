# tests/install: `cmake --install` gives a tree that runs, grades and cross-builds without the sources.
add_test(NAME install.tree_runs_without_sources
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install.tree_runs_without_sources PROPERTIES TIMEOUT 120)
