add_library(mavoid_world terrain.cpp world.cpp city.cpp geodetic.cpp)
target_include_directories(mavoid_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Debian 12 ships GeographicLib with a find module only, no imported target.
target_include_directories(mavoid_world SYSTEM PUBLIC ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(mavoid_world PUBLIC mavoid_geometry ${GeographicLib_LIBRARIES} PRIVATE fmt::fmt)
target_compile_options(mavoid_world PRIVATE ${MAVOID_WARNINGS})

set(MAVOID_TEST_LIBS mavoid_world fmt::fmt)
mavoid_test(world_test terrain_test.cpp placement_test.cpp world_test.cpp city_test.cpp raycast_test.cpp geodetic_test.cpp)
