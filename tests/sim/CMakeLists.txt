# tests/sim: one sub-folder per part of the simulator module.
add_subdirectory(isolation)
