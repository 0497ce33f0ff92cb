find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB COXSWAIN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(coxswain_tests ${COXSWAIN_TEST_SOURCES})
# Each test file keeps its helpers in its own anonymous namespace: no unity build here.
set_target_properties(coxswain_tests PROPERTIES UNITY_BUILD OFF)
target_link_libraries(coxswain_tests PRIVATE coxswain GTest::gtest GTest::gtest_main
                      nlohmann_json::nlohmann_json Eigen3::Eigen coxswain_warnings)
target_compile_definitions(coxswain_tests PRIVATE
  COXSWAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COXSWAIN_CLI_PATH="$<TARGET_FILE:coxswain_cli>")
gtest_discover_tests(coxswain_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The campaign tests alone (the multithreaded code: threads, MPI ranks, resume), for the
# ThreadSanitizer step of tools/ci-hardening.sh, which would otherwise build every test; built on
# request only, their tests are coxswain_tests' own.
add_executable(coxswain_campaign_tests EXCLUDE_FROM_ALL test_campaign.cpp test_campaign_replay.cpp
                                                        test_evaluate.cpp)
set_target_properties(coxswain_campaign_tests PROPERTIES UNITY_BUILD OFF)
target_link_libraries(coxswain_campaign_tests PRIVATE coxswain GTest::gtest GTest::gtest_main
                      nlohmann_json::nlohmann_json coxswain_warnings)
target_compile_definitions(coxswain_campaign_tests PRIVATE
  COXSWAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COXSWAIN_CLI_PATH="$<TARGET_FILE:coxswain_cli>")

add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR}
                 -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)

# Allocation counting replaces the global operator new: its own binary.
add_executable(coxswain_alloc_tests alloc/test_no_allocation.cpp)
target_link_libraries(coxswain_alloc_tests PRIVATE coxswain GTest::gtest GTest::gtest_main coxswain_warnings)
gtest_discover_tests(coxswain_alloc_tests DISCOVERY_TIMEOUT 60)

# The docs' fast generated tables (keys, reproduce, the FCDO's chattering, the guidance
# comparison) against what the CLI prints now; the field battery's are in tools/check-docs.
find_program(COXSWAIN_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(COXSWAIN_DEBIAN_PYTHON AND TARGET coxswain_cli)
  add_test(NAME docs_tables
           COMMAND ${COXSWAIN_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/doc-tables check --fast
                   --cli $<TARGET_FILE:coxswain_cli>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs_tables PROPERTIES TIMEOUT 300)
endif()

# run.mcap read back with the reference reader @mcap/core (Node.js; the npm packages pinned in
# tests/mcap/package-lock.json, installed by `npm ci` in tests/mcap: .ci/run does it). Skipped,
# with the reason, where node or the packages are absent; under CI a missing package fails.
find_program(COXSWAIN_NODE node)
if(COXSWAIN_NODE AND TARGET coxswain_cli)
  add_test(NAME mcap_reader
           COMMAND ${COXSWAIN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mcap/read_back.mjs
                   $<TARGET_FILE:coxswain_cli> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/mcap_work)
  set_tests_properties(mcap_reader PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
elseif(TARGET coxswain_cli)
  add_test(NAME mcap_reader COMMAND ${CMAKE_COMMAND} -E echo
           "skipped: node (Node.js) not found; the MCAP reader test needs it and tests/mcap's npm packages")
  set_tests_properties(mcap_reader PROPERTIES SKIP_REGULAR_EXPRESSION "skipped:")
endif()

# report.html in headless Chromium through Selenium (Debian's chromium, chromium-driver,
# python3-selenium, python3-plotly; .ci/run installs them). tests/report/run.py skips (exit 77)
# with the reason where one is absent, and fails instead under CI.
if(COXSWAIN_DEBIAN_PYTHON AND TARGET coxswain_cli)
  add_test(NAME report_browser
           COMMAND ${COXSWAIN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/report/run.py
                   $<TARGET_FILE:coxswain_cli> ${CMAKE_CURRENT_BINARY_DIR}/report_work)
  set_tests_properties(report_browser PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()

# The same doubles as a reference build (e.g. main's) on the paper's cases, every shipped
# scenario in both AFTC profiles and a thinned field battery (tools/compare-builds): for changes
# that must not move a number. Given a reference build, `ctest -R compare_builds` runs it.
set(COXSWAIN_REFERENCE_BUILD "" CACHE PATH
    "a coxswain build directory whose outputs the test compare_builds checks this build's against")
if(COXSWAIN_REFERENCE_BUILD AND COXSWAIN_DEBIAN_PYTHON AND TARGET coxswain_cli)
  add_test(NAME compare_builds
           COMMAND ${COXSWAIN_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/compare-builds
                   ${COXSWAIN_REFERENCE_BUILD} ${PROJECT_BINARY_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(compare_builds PROPERTIES TIMEOUT 900)
endif()
