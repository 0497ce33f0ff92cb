cmake_minimum_required(VERSION 3.25)
project(coxswain VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Guidance and control of underactuated unmanned surface vehicles")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(COXSWAIN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(COXSWAIN_BUILD_BENCH "Build the Google Benchmark executable" ON)
option(COXSWAIN_BUILD_CLI "Build the coxswain command-line tool" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(coxswain_warnings INTERFACE)
target_compile_options(coxswain_warnings INTERFACE -Wall -Wextra -Wpedantic)

file(GLOB_RECURSE COXSWAIN_LIB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER COXSWAIN_LIB_SOURCES EXCLUDE REGEX "/src/app/")
file(GLOB_RECURSE COXSWAIN_SCENARIO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.yaml)
set(COXSWAIN_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_scenarios.cpp)
add_custom_command(OUTPUT ${COXSWAIN_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DSCENARIO_DIR=${CMAKE_CURRENT_SOURCE_DIR}/scenarios
          -DOUTPUT=${COXSWAIN_EMBEDDED} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  DEPENDS ${COXSWAIN_SCENARIO_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  COMMENT "Embedding shipped scenarios")
add_library(coxswain ${COXSWAIN_LIB_SOURCES} ${COXSWAIN_EMBEDDED})
add_library(coxswain::coxswain ALIAS coxswain)
target_include_directories(coxswain PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(coxswain PRIVATE yaml-cpp nlohmann_json::nlohmann_json
                      $<BUILD_INTERFACE:coxswain_warnings>)
target_compile_definitions(coxswain PRIVATE
  COXSWAIN_VERSION="${PROJECT_VERSION}")
set_target_properties(coxswain PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME coxswain)

if(COXSWAIN_BUILD_CLI)
  file(GLOB COXSWAIN_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
  add_executable(coxswain_cli ${COXSWAIN_APP_SOURCES})
  set_target_properties(coxswain_cli PROPERTIES OUTPUT_NAME coxswain)
  target_link_libraries(coxswain_cli PRIVATE coxswain nlohmann_json::nlohmann_json coxswain_warnings)
  target_compile_definitions(coxswain_cli PRIVATE
    COXSWAIN_VERSION_STRING="${PROJECT_VERSION}"
    COXSWAIN_SCRIPT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts"
    COXSWAIN_INSTALLED_SCRIPT_DIR="${CMAKE_INSTALL_FULL_DATADIR}/coxswain/scripts")
  install(TARGETS coxswain_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

install(TARGETS coxswain EXPORT coxswainTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/coxswain DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/coxswain/scenarios)
install(DIRECTORY scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/coxswain/scripts)
install(EXPORT coxswainTargets NAMESPACE coxswain:: FILE coxswainTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coxswain)
configure_package_config_file(cmake/coxswainConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/coxswainConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coxswain)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/coxswainConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/coxswainConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/coxswainConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coxswain)

if(COXSWAIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(COXSWAIN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
