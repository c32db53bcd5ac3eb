# GDAL/OGR and GeographicLib part of the io layer, included by src/io/CMakeLists.txt.
# Link the io library with GDAL::GDAL and GeographicLib (Debian 12 ships only
# FindGeographicLib.cmake, no imported target: ${GeographicLib_LIBRARIES} and
# ${GeographicLib_INCLUDE_DIRS} after find_package(GeographicLib) with
# /usr/share/cmake/geographiclib on CMAKE_MODULE_PATH).
list(APPEND MAVOID_IO_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/gdal_support.cpp
  ${CMAKE_CURRENT_LIST_DIR}/geodetic.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dem.cpp
  ${CMAKE_CURRENT_LIST_DIR}/footprints.cpp)
# gdal_io_test.cpp needs the compile definition MAVOID_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/test-data"
# (the environment variable MAVOID_TEST_DATA overrides it) and links GDAL::GDAL itself, since
# it writes its own small rasters.
list(APPEND MAVOID_IO_TESTS ${CMAKE_CURRENT_LIST_DIR}/gdal_io_test.cpp)
