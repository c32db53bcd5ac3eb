# The link: MAVLink 2 frames and messages as pure bytes to structs (no sockets, no clocks).
add_library(mavoid_link frame.cpp messages.cpp)
target_include_directories(mavoid_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(mavoid_link PRIVATE ${MAVOID_WARNINGS})

set(MAVOID_TEST_LIBS mavoid_link)
mavoid_test(link_test frame_test.cpp)
