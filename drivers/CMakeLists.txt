# Hardware adapters (SICK TiM, Ez-Wheel, teleoperation) and the simulated field that replaces them.
engrais_add_subdirectories()
