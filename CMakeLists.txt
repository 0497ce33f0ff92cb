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
option(COXSWAIN_BUILD_PYTHON "Build the Python module coxswain (python3-dev, pybind11-dev)" ON)
option(COXSWAIN_WITH_MPI "Campaigns across processes with MPI (coxswain campaign under mpirun)" OFF)
# Hardening (docs/reliability.md, tools/ci-hardening.sh): sanitizers for every target, and the
# libFuzzer targets fuzz/fuzz_* (clang only).
set(COXSWAIN_SANITIZE "" CACHE STRING
    "Sanitizers for every target, e.g. address,undefined (ON means address,undefined)")
option(COXSWAIN_BUILD_FUZZ "Build the libFuzzer targets of fuzz/ (needs clang)" OFF)
if(COXSWAIN_SANITIZE STREQUAL "ON" OR COXSWAIN_SANITIZE STREQUAL "TRUE")
  set(COXSWAIN_SANITIZE "address,undefined")
endif()
if(COXSWAIN_SANITIZE AND NOT COXSWAIN_SANITIZE MATCHES "^(OFF|FALSE|NO|0)$")
  add_compile_options(-fsanitize=${COXSWAIN_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${COXSWAIN_SANITIZE})
else()
  set(COXSWAIN_SANITIZE "")
endif()
if(COXSWAIN_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "COXSWAIN_BUILD_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage feedback from the whole library
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Eigen: the navigation filter's matrix algebra (Debian: libeigen3-dev). Header-only and used in
# the library's sources only, so that nothing installed needs it.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# NLopt: the optimizers of `coxswain tune` (docs/tune.md). Debian: libnlopt-cxx-dev.
find_package(NLopt CONFIG QUIET)
if(TARGET NLopt::nlopt)
  set(COXSWAIN_NLOPT NLopt::nlopt)
elseif(TARGET NLopt::nlopt_cxx)
  set(COXSWAIN_NLOPT NLopt::nlopt_cxx)
else()
  message(FATAL_ERROR "coxswain needs NLopt (the optimizers of `coxswain tune`): install "
                      "libnlopt-cxx-dev (tools/install-deps.sh), or point NLopt_DIR at its "
                      "NLoptConfig.cmake")
endif()

add_library(coxswain_warnings INTERFACE)
target_compile_options(coxswain_warnings INTERFACE -Wall -Wextra -Wpedantic)

file(GLOB_RECURSE COXSWAIN_LIB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER COXSWAIN_LIB_SOURCES EXCLUDE REGEX "/src/app/")
list(FILTER COXSWAIN_LIB_SOURCES EXCLUDE REGEX "/src/experiment/campaign/mpi_transport\\.cpp$")
file(GLOB_RECURSE COXSWAIN_SCENARIO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.yaml
     ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.plan ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.csv
     ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.waypoints)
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
target_link_libraries(coxswain PRIVATE yaml-cpp nlohmann_json::nlohmann_json ${COXSWAIN_NLOPT}
                      $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:coxswain_warnings>)
target_compile_definitions(coxswain PRIVATE
  COXSWAIN_VERSION="${PROJECT_VERSION}")
set_target_properties(coxswain PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME coxswain)
# Random samples (campaigns, sensor noise) must be the same doubles everywhere: no fused
# multiply-add (docs/campaigns.md).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/core/random.cpp src/experiment/campaign/random.cpp
                              src/sensor/sensor_channel.cpp src/environment/current.cpp
                              src/environment/wind.cpp src/environment/waves.cpp
                              src/environment/weather.cpp
                              PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()

# MPI transport for campaigns: a separate library, so that libcoxswain itself never needs MPI.
if(COXSWAIN_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_library(coxswain_mpi STATIC src/experiment/campaign/mpi_transport.cpp)
  target_link_libraries(coxswain_mpi PUBLIC coxswain MPI::MPI_CXX PRIVATE coxswain_warnings)
  target_compile_definitions(coxswain_mpi PUBLIC COXSWAIN_WITH_MPI=1)
endif()

if(COXSWAIN_BUILD_CLI)
  file(GLOB COXSWAIN_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
  add_executable(coxswain_cli ${COXSWAIN_APP_SOURCES})
  set_target_properties(coxswain_cli PROPERTIES OUTPUT_NAME coxswain)
  target_link_libraries(coxswain_cli PRIVATE coxswain nlohmann_json::nlohmann_json coxswain_warnings)
  if(COXSWAIN_WITH_MPI)
    target_link_libraries(coxswain_cli PRIVATE coxswain_mpi)
  endif()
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
  if(COXSWAIN_WITH_MPI AND TARGET coxswain_tests)
    # tests/test_campaign.cpp then also compares a run under mpirun with the threaded run.
    target_compile_definitions(coxswain_tests PRIVATE COXSWAIN_TEST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endif()
if(COXSWAIN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# Not in sanitizer or fuzzer builds: an instrumented module cannot load into the interpreter.
if(COXSWAIN_BUILD_PYTHON AND NOT COXSWAIN_SANITIZE AND NOT COXSWAIN_BUILD_FUZZ)
  add_subdirectory(python)
endif()
if(COXSWAIN_SANITIZE)
  # A sanitized static library needs the sanitizer runtime wherever it is linked (installed too).
  target_link_options(coxswain INTERFACE -fsanitize=${COXSWAIN_SANITIZE})
endif()
if(COXSWAIN_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
