# The link: MAVLink 2 frames and messages as pure bytes to structs (no sockets, no clocks).
add_library(mavoid_link frame.cpp messages.cpp mission_protocol.cpp ground_link.cpp)
target_include_directories(mavoid_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(mavoid_link PRIVATE ${MAVOID_WARNINGS})

set(MAVOID_TEST_LIBS mavoid_link)
mavoid_test(link_test frame_test.cpp mission_protocol_test.cpp)

# The codec checked byte for byte against node-mavlink, an independent implementation (LGPL,
# test only; scripts/install-node-test-deps.sh puts it in node/node_modules).
if(MAVOID_TESTS)
  add_executable(mavlink_vectors mavlink_vectors.cpp)
  target_link_libraries(mavlink_vectors PRIVATE mavoid_link nlohmann_json::nlohmann_json)
  target_compile_options(mavlink_vectors PRIVATE ${MAVOID_WARNINGS})
  find_program(MAVOID_NODE node)
  if(MAVOID_NODE)
    add_test(NAME link_crosscheck_node
             COMMAND ${MAVOID_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/node/crosscheck.mjs $<TARGET_FILE:mavlink_vectors>
                     ${CMAKE_CURRENT_SOURCE_DIR}/dialect/mavoid.xml)
    set_tests_properties(link_crosscheck_node PROPERTIES LABELS "unit;node" TIMEOUT 120)
  endif()
endif()

# The simulated aircraft as a MAVLink vehicle: the codec on the simulation's interface.
add_library(mavoid_link_vehicle vehicle_link.cpp)
target_link_libraries(mavoid_link_vehicle PUBLIC mavoid_link mavoid_sim)
target_compile_options(mavoid_link_vehicle PRIVATE ${MAVOID_WARNINGS})
# AUTOPILOT_VERSION says which mavoid flies.
target_compile_definitions(mavoid_link_vehicle PRIVATE MAVOID_VERSION_MAJOR=${PROJECT_VERSION_MAJOR}
                           MAVOID_VERSION_MINOR=${PROJECT_VERSION_MINOR} MAVOID_VERSION_PATCH=${PROJECT_VERSION_PATCH})

set(MAVOID_TEST_LIBS mavoid_link_vehicle mavoid_fixtures)
mavoid_test(link_vehicle_test vehicle_link_test.cpp ground_link_test.cpp)
