# editor: statechart model (Qt Core/Gui), code generation to course-template C, and the editor widgets.
# Filled by the statechart issue; ui/ is built only with KS_BUILD_GUI.
