add_executable(mavoid main.cpp plan_command.cpp)
target_link_libraries(mavoid PRIVATE mavoid_io CLI11::CLI11 fmt::fmt)
target_compile_options(mavoid PRIVATE ${MAVOID_WARNINGS})

# End-to-end tests of the program as a user runs it.
if(MAVOID_TESTS)
  add_test(NAME cli.plan_default_city COMMAND ${CMAKE_COMMAND} -DMAVOID=$<TARGET_FILE:mavoid>
           -DOUT=${CMAKE_BINARY_DIR}/cli-test -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
  set_tests_properties(cli.plan_default_city PROPERTIES LABELS cli)
endif()
