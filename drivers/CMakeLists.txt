# Hardware adapters (SICK TiM, Ez-Wheel, teleoperation) and the simulated field that replaces them.
# Each driver folder adds its OBJECT library's objects to engrais_drivers.
add_library(engrais_drivers INTERFACE)
engrais_add_subdirectories()
