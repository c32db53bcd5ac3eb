# Benchmarks (docs/benchmarks.md). OMPL 1.5.2 is a side-by-side baseline only. Its CMake
# config exports no target, and its OMPL_INCLUDE_DIRS lists /usr/include, which as a SYSTEM
# directory would break the standard library's #include_next; so only its own header
# directory is used and libompl.so is linked directly (docs/architecture.md, "Dependencies").
find_package(ompl CONFIG REQUIRED PATHS /usr/share/ompl/cmake)
if(NOT OMPL_VERSION VERSION_EQUAL 1.5.2)
  message(WARNING "OMPL ${OMPL_VERSION}: the baseline was written against 1.5.2")
endif()
find_library(MAVOID_OMPL_LIBRARY NAMES ompl REQUIRED)
find_package(benchmark REQUIRED)

add_executable(mavoid_bench_planner planner_bench.cpp ompl_baselines.cpp)
target_include_directories(mavoid_bench_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
target_link_libraries(mavoid_bench_planner PRIVATE mavoid_planning ${MAVOID_OMPL_LIBRARY} fmt::fmt
                      nlohmann_json::nlohmann_json)
target_compile_options(mavoid_bench_planner PRIVATE ${MAVOID_WARNINGS})

add_executable(mavoid_bench_micro micro_bench.cpp)
target_link_libraries(mavoid_bench_micro PRIVATE mavoid_reactive mavoid_planning benchmark::benchmark)
target_compile_options(mavoid_bench_micro PRIVATE ${MAVOID_WARNINGS})

add_executable(mavoid_bench_sim sim_bench.cpp)
target_link_libraries(mavoid_bench_sim PRIVATE mavoid_sim benchmark::benchmark)
target_compile_options(mavoid_bench_sim PRIVATE ${MAVOID_WARNINGS})

# Its own binary: it replaces the global operator new to measure the replan's heap.
add_executable(mavoid_bench_replan replan_bench.cpp)
target_link_libraries(mavoid_bench_replan PRIVATE mavoid_sim benchmark::benchmark)
target_compile_options(mavoid_bench_replan PRIVATE ${MAVOID_WARNINGS})

# The MAVLink codec's throughput; src/link/node/codec_bench.mjs runs it beside node-mavlink.
add_executable(mavoid_bench_link link_bench.cpp)
target_link_libraries(mavoid_bench_link PRIVATE mavoid_link benchmark::benchmark)
target_compile_options(mavoid_bench_link PRIVATE ${MAVOID_WARNINGS})
