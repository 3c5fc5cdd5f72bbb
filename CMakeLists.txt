cmake_minimum_required(VERSION 3.25)
project(Talus VERSION 0.1.0 LANGUAGES C CXX)

# Layers, lowest first. A layer links (and includes) only layers listed before it.
# core -> blocks -> joints -> contact -> engine -> keyblock -> flow -> io -> app -> cli
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(TALUS_WERROR "Treat warnings as errors" OFF)
option(TALUS_BUILD_TESTS "Build the unit tests" ON)
option(TALUS_BUILD_BENCH "Build the benchmarks" ON)
option(TALUS_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
option(TALUS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(fcl REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(toml11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
if(TALUS_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(TALUS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Common compile options for every Talus target.
add_library(talus_options INTERFACE)
target_compile_options(talus_options INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${TALUS_WERROR}>:-Werror>
  # GCC 12 at -O2/-O3 reports false -Wrestrict warnings inside libstdc++ for `"literal" + std::string`
  # (GCC bug 105329, fixed in GCC 13); the warning is off for GCC 12 only.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
if(TALUS_SANITIZE)
  target_compile_options(talus_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(talus_options INTERFACE -fsanitize=address,undefined)
endif()
install(TARGETS talus_options EXPORT TalusTargets)

# talus_add_layer(name SOURCES... ) -> target talus_<name>, alias talus::<name>
function(talus_add_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(L_SOURCES)
    add_library(talus_${name} ${L_SOURCES})
    set(scope PUBLIC)
  else()  # a layer with headers only
    add_library(talus_${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(talus::${name} ALIAS talus_${name})
  set_target_properties(talus_${name} PROPERTIES EXPORT_NAME ${name})
  if(L_SOURCES)
    set_target_properties(talus_${name} PROPERTIES OUTPUT_NAME talus_${name})
    target_link_libraries(talus_${name} PRIVATE ${L_PRIVATE_DEPS})
  endif()
  target_include_directories(talus_${name} ${scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/talus>)
  target_link_libraries(talus_${name} ${scope} talus_options ${L_PUBLIC_DEPS})
  install(TARGETS talus_${name} EXPORT TalusTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/talus/${name}
    FILES_MATCHING PATTERN "*.hpp")
endfunction()

add_subdirectory(core)
add_subdirectory(blocks)
add_subdirectory(joints)
add_subdirectory(contact)
add_subdirectory(engine)
add_subdirectory(keyblock)
add_subdirectory(flow)
add_subdirectory(io)
add_subdirectory(app)
add_subdirectory(cli)
include(cmake/TalusPython.cmake)  # python/: the module talus (TALUS_PYTHON), and TALUS_PARAVIEW_TESTS

# Umbrella target.
add_library(talus_talus INTERFACE)
add_library(talus::talus ALIAS talus_talus)
set_target_properties(talus_talus PROPERTIES EXPORT_NAME talus)
target_link_libraries(talus_talus INTERFACE talus_core talus_blocks talus_joints talus_contact talus_engine
  talus_keyblock talus_flow talus_io talus_app)
install(TARGETS talus_talus EXPORT TalusTargets)

install(EXPORT TalusTargets NAMESPACE talus:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Talus)
configure_package_config_file(cmake/TalusConfig.cmake.in ${PROJECT_BINARY_DIR}/TalusConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Talus)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/TalusConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/TalusConfig.cmake ${PROJECT_BINARY_DIR}/TalusConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Talus)

if(TALUS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TALUS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TALUS_FUZZ)
  add_subdirectory(fuzz)
endif()
