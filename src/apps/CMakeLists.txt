# The command-line edge: option parsing and file output over the layers below.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # Debian 12: libcpp-httplib-dev 0.11, the cockpit's server

add_library(mavoid_apps cli.cpp cli_support.cpp plan_command.cpp fly_command.cpp udp_link.cpp campaign_command.cpp
  popup_campaign_command.cpp cockpit_command.cpp)
target_include_directories(mavoid_apps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mavoid_apps PUBLIC mavoid_ground mavoid_report mavoid_link_vehicle CLI11::CLI11 PRIVATE fmt::fmt
                      PkgConfig::HTTPLIB)

# The cockpit's page, beside the program (build/share/mavoid/cockpit): our files, and three.js
# from the npm package that scripts/install-web-deps.sh puts in cockpit/web/node_modules (the
# page draws its 2-D map without it).
set(MAVOID_COCKPIT_ASSETS ${CMAKE_BINARY_DIR}/share/mavoid/cockpit)
set(MAVOID_COCKPIT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cockpit/web/index.html ${CMAKE_CURRENT_SOURCE_DIR}/cockpit/web/app.js
    ${CMAKE_CURRENT_SOURCE_DIR}/cockpit/web/style.css)
set(MAVOID_THREE ${CMAKE_CURRENT_SOURCE_DIR}/cockpit/web/node_modules/three/build/three.module.min.js)
add_custom_command(OUTPUT ${MAVOID_COCKPIT_ASSETS}/index.html
  COMMAND ${CMAKE_COMMAND} -E make_directory ${MAVOID_COCKPIT_ASSETS}
  COMMAND ${CMAKE_COMMAND} -E copy ${MAVOID_COCKPIT_SOURCES} ${MAVOID_COCKPIT_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DSRC=${MAVOID_THREE} -DDST=${MAVOID_COCKPIT_ASSETS}/three.module.min.js
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cockpit/copy_if_present.cmake
  DEPENDS ${MAVOID_COCKPIT_SOURCES}
  COMMENT "The cockpit's page")
add_custom_target(mavoid_cockpit_assets ALL DEPENDS ${MAVOID_COCKPIT_ASSETS}/index.html)
target_compile_options(mavoid_apps PRIVATE ${MAVOID_WARNINGS})

add_executable(mavoid main.cpp)
target_link_libraries(mavoid PRIVATE mavoid_apps)
target_compile_options(mavoid PRIVATE ${MAVOID_WARNINGS})

# End-to-end tests of the program as a user runs it.
if(MAVOID_TESTS)
  add_test(NAME cli.plan_default_city COMMAND ${CMAKE_COMMAND} -DMAVOID=$<TARGET_FILE:mavoid>
           -DOUT=${CMAKE_BINARY_DIR}/cli-test -DDATA=${CMAKE_SOURCE_DIR}/test-data
           -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
  set_tests_properties(cli.plan_default_city PROPERTIES LABELS cli)
  add_test(NAME cli.fly COMMAND ${CMAKE_COMMAND} -DMAVOID=$<TARGET_FILE:mavoid>
           -DOUT=${CMAKE_BINARY_DIR}/cli-fly-test -DDATA=${CMAKE_SOURCE_DIR}/test-data -DSOURCE=${CMAKE_SOURCE_DIR}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_fly_test.cmake)
  set_tests_properties(cli.fly PROPERTIES LABELS cli TIMEOUT 180)
  add_test(NAME cli.campaign COMMAND ${CMAKE_COMMAND} -DMAVOID=$<TARGET_FILE:mavoid>
           -DOUT=${CMAKE_BINARY_DIR}/cli-campaign-test -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_campaign_test.cmake)
  set_tests_properties(cli.campaign PROPERTIES LABELS cli TIMEOUT 120)
  add_test(NAME cli.city_campaign COMMAND ${CMAKE_COMMAND} -DMAVOID=$<TARGET_FILE:mavoid>
           -DOUT=${CMAKE_BINARY_DIR}/cli-city-campaign-test -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_city_campaign_test.cmake)
  set_tests_properties(cli.city_campaign PROPERTIES LABELS cli TIMEOUT 120)
  add_test(NAME cli.popup_campaign COMMAND ${CMAKE_COMMAND} -DMAVOID=$<TARGET_FILE:mavoid>
           -DOUT=${CMAKE_BINARY_DIR}/cli-popup-campaign-test -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_popup_campaign_test.cmake)
  set_tests_properties(cli.popup_campaign PROPERTIES LABELS cli TIMEOUT 180)
  # node-mavlink as an independent ground station flying `mavoid sim` over UDP on loopback
  # (src/link/node, installed by scripts/install-node-test-deps.sh).
  find_program(MAVOID_NODE node)
  if(MAVOID_NODE)
    # A node script run against the mavoid program: SCRIPT MAVOID SOURCE_DIR WORK_DIR, the work
    # folder under the build tree.
    function(mavoid_node_cli_test name script work labels timeout)
      add_test(NAME ${name} COMMAND ${MAVOID_NODE} ${script} $<TARGET_FILE:mavoid> ${CMAKE_SOURCE_DIR}
                                    ${CMAKE_BINARY_DIR}/${work})
      set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
    endfunction()
    mavoid_node_cli_test(cli.sim_ground_station ${CMAKE_SOURCE_DIR}/src/link/node/ground_station.mjs cli-sim-ground-station "cli;node" 150)
    # mavoid cockpit flying mavoid sim, through the cockpit's HTTP side as its page uses it.
    mavoid_node_cli_test(cli.cockpit_live ${CMAKE_CURRENT_SOURCE_DIR}/cockpit/test/cockpit_live.mjs cli-cockpit-live "cli;node" 200)
    # The page in headless Chromium (Debian's), driven by playwright-core (src/apps/cockpit/test).
    mavoid_node_cli_test(cli.cockpit_browser ${CMAKE_CURRENT_SOURCE_DIR}/cockpit/test/cockpit_browser.mjs cli-cockpit-browser "cli;node;browser" 200)
    # The page over a city (a plan through clicked waypoints) and over a real DEM flown live.
    mavoid_node_cli_test(cli.cockpit_worlds ${CMAKE_CURRENT_SOURCE_DIR}/cockpit/test/cockpit_worlds.mjs cli-cockpit-worlds "cli;node;browser" 220)
    # node-mavlink as a vehicle that is not mavoid's, against the cockpit.
    mavoid_node_cli_test(cli.cockpit_foreign_vehicle ${CMAKE_CURRENT_SOURCE_DIR}/cockpit/test/cockpit_foreign_vehicle.mjs cli-cockpit-foreign-vehicle "cli;node" 150)
  endif()
  add_test(NAME cli.output_folder COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_output_test.sh $<TARGET_FILE:mavoid>
           ${CMAKE_BINARY_DIR}/cli-output-test ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli.output_folder PROPERTIES LABELS cli TIMEOUT 180)
  add_test(NAME cli.numeric_options COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_options_test.sh $<TARGET_FILE:mavoid>
           ${CMAKE_BINARY_DIR}/cli-options-test)
  set_tests_properties(cli.numeric_options PROPERTIES LABELS cli TIMEOUT 300)
endif()
