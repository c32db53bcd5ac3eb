# World files, atomic writes, path exports and SVG maps; included by src/io/CMakeLists.txt.
list(APPEND MAVOID_IO_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/world_json.cpp
  ${CMAKE_CURRENT_LIST_DIR}/atomic_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/path_export.cpp
  ${CMAKE_CURRENT_LIST_DIR}/svg.cpp)
list(APPEND MAVOID_IO_TESTS ${CMAKE_CURRENT_LIST_DIR}/export_test.cpp)
