# Architecture checks (no build needed): cmake -P scripts run as tests, label "unit".
set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_service_boundaries.cmake)
add_test(NAME Architecture.NoServiceUsesAnotherServicesCode
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -P ${check})
# The check itself: a fixture tree with one violation of each kind must be caught, each named.
add_test(NAME Architecture.BoundaryCheckCatchesViolations
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixture -P ${check})
set_tests_properties(Architecture.NoServiceUsesAnotherServicesCode PROPERTIES LABELS "unit;architecture")
set_tests_properties(Architecture.BoundaryCheckCatchesViolations PROPERTIES LABELS "unit;architecture"
  PASS_REGULAR_EXPRESSION "found 3 violation")
