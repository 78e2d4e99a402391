# Finds QCustomPlot (Qt 6 build; the IDE's Plots panel): defines QCustomPlot::QCustomPlot.
# Debian/Ubuntu: libqcustomplot-dev (libQCustomPlotQt6.so). Elsewhere set QCUSTOMPLOT_LIBRARY /
# QCUSTOMPLOT_INCLUDE_DIR by hand. The Qt 5 build (libQCustomPlot.so) must not be picked: it would
# load Qt 5 beside Qt 6.
find_package(Qt6 6.4 QUIET COMPONENTS Widgets PrintSupport)   # its link interface
find_library(QCUSTOMPLOT_LIBRARY NAMES QCustomPlotQt6 qcustomplot-qt6 qcustomplotqt6)
find_path(QCUSTOMPLOT_INCLUDE_DIR qcustomplot.h PATH_SUFFIXES qcustomplot qt6)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(QCustomPlot REQUIRED_VARS QCUSTOMPLOT_LIBRARY QCUSTOMPLOT_INCLUDE_DIR)
if(QCustomPlot_FOUND AND NOT TARGET QCustomPlot::QCustomPlot)
  add_library(QCustomPlot::QCustomPlot SHARED IMPORTED)
  set_target_properties(QCustomPlot::QCustomPlot PROPERTIES
    IMPORTED_LOCATION "${QCUSTOMPLOT_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${QCUSTOMPLOT_INCLUDE_DIR}"
    INTERFACE_COMPILE_DEFINITIONS QCUSTOMPLOT_USE_LIBRARY
    INTERFACE_LINK_LIBRARIES "Qt6::Widgets;Qt6::PrintSupport")
endif()
