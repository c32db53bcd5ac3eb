cmake_minimum_required(VERSION 3.25)
project(mavoid VERSION 0.1.0 LANGUAGES CXX)

# Layers, each a library that depends only on those beneath it (docs/architecture.md):
#   geometry <- world <- planning <- io <- apps
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(MAVOID_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MAVOID_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(MAVOID_BENCH "Build the benchmarks (Google Benchmark, OMPL baseline)" ON)
option(MAVOID_TESTS "Build the unit tests" ON)

# Warnings are errors in the project's own code; third-party headers come in as SYSTEM.
set(MAVOID_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false -Wrestrict positives inside std::string at -O3 (GCC bug 105329).
  list(APPEND MAVOID_WARNINGS -Wno-restrict)
endif()
if(MAVOID_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MAVOID_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GDAL REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)  # Debian ships a find module only
find_package(GeographicLib REQUIRED)

if(MAVOID_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# mavoid_layer(NAME SOURCES... DEPS ...): one library per layer, tests beside the code.
function(mavoid_test name)
  if(MAVOID_TESTS)
    add_executable(${name} ${ARGN})
    target_compile_options(${name} PRIVATE ${MAVOID_WARNINGS})
    target_link_libraries(${name} PRIVATE ${MAVOID_TEST_LIBS} GTest::gtest_main)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  endif()
endfunction()

add_subdirectory(src/geometry)
add_subdirectory(src/world)
add_subdirectory(src/planning)
add_subdirectory(src/io)
add_subdirectory(src/apps)
if(MAVOID_BENCH)
  add_subdirectory(bench)
endif()
if(MAVOID_FUZZ)
  add_subdirectory(fuzz)
endif()
