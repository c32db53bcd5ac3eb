# Pictures and report pages drawn from results: the plan, a flight's ground track and altitude
# profile, a campaign's rate plot, and the report.html page beside them. Reads results, writes
# text; the files themselves are written by the apps through io's atomic writes.
add_library(mavoid_report
  plan_svg.cpp                                                 # plan.svg
  ground_track_svg.cpp                                         # a flight's ground_track.svg
  altitude_profile_svg.cpp                                     # a flight's altitude_profile.svg
  rate_plot.cpp                                                # a campaign's collision_rate.svg
  report_page.cpp)                                             # report.html
target_include_directories(mavoid_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavoid_report PUBLIC mavoid_io PRIVATE fmt::fmt)
target_compile_options(mavoid_report PRIVATE ${MAVOID_WARNINGS})

set(MAVOID_TEST_LIBS mavoid_report mavoid_fixtures fmt::fmt)
mavoid_test(report_test plan_svg_test.cpp flight_pictures_test.cpp rate_plot_test.cpp)
