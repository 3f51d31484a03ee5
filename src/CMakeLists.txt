# One library per module; each links only what it needs (core: Eigen alone).
add_subdirectory(core)
add_subdirectory(label)
add_subdirectory(solve)
add_subdirectory(io)
add_subdirectory(eval)
add_subdirectory(scan)
add_subdirectory(shot)
add_subdirectory(retarget)
