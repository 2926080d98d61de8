# rotamag-sensitivity: seed ch.2 sec.4.4, the planner's viscosity 15 % over / under the truth (docs/physics.md,
# "Sensitivity to the planner's viscosity"). Prints the table as markdown. No DDS. The computation is a header
# (rotamag_sensitivity) shared with its unit tests (tests/unit/plant/test_sensitivity_sec44.cpp).
add_library(rotamag_sensitivity INTERFACE)
target_include_directories(rotamag_sensitivity INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rotamag_sensitivity INTERFACE rotamag_plant rotamag_core)
add_executable(rotamag-sensitivity main.cpp)
target_link_libraries(rotamag-sensitivity PRIVATE rotamag_sensitivity CLI11::CLI11)
set_target_properties(rotamag-sensitivity PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
