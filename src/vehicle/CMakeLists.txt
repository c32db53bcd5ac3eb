# The contract between the flight computer and the airframe: sensor readings in, actuator
# commands out (docs/architecture.md, "The aircraft and the plant"). Headers only.
add_library(mavoid_vehicle INTERFACE)
target_include_directories(mavoid_vehicle INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavoid_vehicle INTERFACE mavoid_geometry)
