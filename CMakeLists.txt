cmake_minimum_required(VERSION 3.20)
project(mloco VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-Wall -Wextra)

# AddressSanitizer + UndefinedBehaviorSanitizer build of everything (CI builds it into build-asan/,
# see .ci/run): any report aborts the test that caused it.
option(MLOCO_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(MLOCO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer harnesses of the file readers (fuzz/); needs clang: CC=clang CXX=clang++.
option(MLOCO_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)
if(MLOCO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MLOCO_FUZZ needs clang (configure with CC=clang CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# One library per top-level folder; every .cpp below the folder belongs to it, so adding a file
# needs no CMake edit. Dependencies point one way: core <- world <- robots <- planner <- locomotion <- apps.
function(mloco_library name)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  # A folder with headers only (or nothing yet) still gets its target, as an interface library.
  if(sources)
    set(scope PUBLIC)
    add_library(mloco_${name} STATIC ${sources})
  else()
    set(scope INTERFACE)
    add_library(mloco_${name} INTERFACE)
  endif()
  add_library(mloco::${name} ALIAS mloco_${name})
  target_include_directories(mloco_${name} ${scope} ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(mloco_${name} ${scope} ${ARGN})
endfunction()

# Text files compiled into the binary (the default world, the replay viewer) live in generated/.
include(cmake/embed.cmake)

mloco_library(core Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads)
mloco_library(world mloco::core PkgConfig::ODE)
mloco_embed(mloco_world default_world ${CMAKE_CURRENT_SOURCE_DIR}/world/default_world.yaml)
add_library(mloco_urdfdom INTERFACE)
target_include_directories(mloco_urdfdom INTERFACE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(mloco_urdfdom INTERFACE ${urdfdom_LIBRARIES})
add_library(mloco_ompl INTERFACE)
target_include_directories(mloco_ompl INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(mloco_ompl INTERFACE ${OMPL_LIBRARIES})
mloco_library(robots mloco::world mloco_urdfdom)
mloco_embed(mloco_robots gorilla2_urdf ${CMAKE_CURRENT_SOURCE_DIR}/robots/gorilla2/gorilla2.urdf)
mloco_embed(mloco_robots gorilla2_semantics ${CMAKE_CURRENT_SOURCE_DIR}/robots/gorilla2/gorilla2.semantics.yaml)
mloco_library(planner mloco::robots mloco_ompl fcl)
mloco_embed(mloco_planner default_modes ${CMAKE_CURRENT_SOURCE_DIR}/planner/default_modes.yaml)
mloco_library(locomotion mloco::planner)
mloco_embed(mloco_locomotion hold_params ${CMAKE_CURRENT_SOURCE_DIR}/locomotion/hold/hold_params.yaml)
mloco_embed(mloco_locomotion transitions_params ${CMAKE_CURRENT_SOURCE_DIR}/locomotion/transitions/transitions_params.yaml)
mloco_embed(mloco_locomotion brachiation_params ${CMAKE_CURRENT_SOURCE_DIR}/locomotion/brachiation/brachiation_params.yaml)
mloco_embed(mloco_locomotion quadruped_params ${CMAKE_CURRENT_SOURCE_DIR}/locomotion/quadruped/quadruped_params.yaml)
mloco_embed(mloco_locomotion walking_params ${CMAKE_CURRENT_SOURCE_DIR}/locomotion/walking/walking_params.yaml)
mloco_embed(mloco_locomotion biped_params ${CMAKE_CURRENT_SOURCE_DIR}/locomotion/biped/biped_params.yaml)
mloco_embed(mloco_locomotion hang_transitions_params ${CMAKE_CURRENT_SOURCE_DIR}/locomotion/transitions/hang_transitions_params.yaml)

file(GLOB_RECURSE app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
list(FILTER app_sources EXCLUDE REGEX "/apps/main\\.cpp$")
add_library(mloco_apps STATIC ${app_sources})
target_include_directories(mloco_apps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(mloco_apps PUBLIC mloco::locomotion CLI11::CLI11 PkgConfig::CAIRO)
add_executable(mloco apps/main.cpp)
target_link_libraries(mloco PRIVATE mloco_apps)

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
if(bench_sources)
  add_executable(mloco_bench ${bench_sources})
  target_link_libraries(mloco_bench PRIVATE mloco_apps benchmark::benchmark)
  target_compile_definitions(mloco_bench PRIVATE MLOCO_SHARED_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../shared"
                                             MLOCO_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

if(MLOCO_FUZZ)
  file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/*_fuzzer.cpp)
  foreach(source ${fuzz_sources})
    get_filename_component(name ${source} NAME_WE)
    add_executable(mloco_${name} ${source})
    target_link_libraries(mloco_${name} PRIVATE mloco::robots)
    target_link_options(mloco_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

enable_testing()
include(GoogleTest)
# One test binary per folder: tests/<folder>/*_test.cpp -> mloco_<folder>_tests.
foreach(folder core world robots planner locomotion apps)
  file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/${folder}/*_test.cpp)
  if(test_sources)
    add_executable(mloco_${folder}_tests ${test_sources})
    if(folder STREQUAL "apps")
      target_link_libraries(mloco_${folder}_tests PRIVATE mloco_apps GTest::gtest_main GTest::gmock)
    else()
      target_link_libraries(mloco_${folder}_tests PRIVATE mloco::${folder} GTest::gtest_main GTest::gmock)
    endif()
    target_compile_definitions(mloco_${folder}_tests PRIVATE
      MLOCO_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      MLOCO_BINARY_DIR="${CMAKE_BINARY_DIR}"
      MLOCO_SHARED_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../shared")
    gtest_discover_tests(mloco_${folder}_tests
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
      DISCOVERY_TIMEOUT 60
      PROPERTIES TIMEOUT 600)
  endif()
endforeach()
# The CLI tests run the real binary.
if(TARGET mloco_apps_tests)
  add_dependencies(mloco_apps_tests mloco)
endif()

# Browser replay viewer ------------------------------------------------------------------------------
# viewer/ (three.js) is bundled by esbuild into one script that mloco_apps embeds in every HTML replay.
# npm ci installs the locked packages into the build tree, so the source tree stays clean and several
# build directories do not race on one node_modules.
find_program(NPM_EXECUTABLE npm REQUIRED)
find_program(NODE_EXECUTABLE node REQUIRED)
set(viewer_dir ${CMAKE_CURRENT_SOURCE_DIR}/viewer)
set(viewer_build ${CMAKE_BINARY_DIR}/viewer)
set(viewer_modules ${viewer_build}/node_modules)
set(viewer_bundle ${CMAKE_BINARY_DIR}/generated/viewer.js)
file(GLOB viewer_sources CONFIGURE_DEPENDS ${viewer_dir}/src/*.js)
add_custom_command(
  OUTPUT ${viewer_modules}/.package-lock.json
  COMMAND ${CMAKE_COMMAND} -E make_directory ${viewer_build}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${viewer_dir}/package.json ${viewer_dir}/package-lock.json ${viewer_build}
  COMMAND ${NPM_EXECUTABLE} ci --no-audit --no-fund --prefix ${viewer_build}
  DEPENDS ${viewer_dir}/package.json ${viewer_dir}/package-lock.json
  COMMENT "Installing the replay viewer's npm packages (npm ci)")
add_custom_command(
  OUTPUT ${viewer_bundle}
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${viewer_modules}
          ${viewer_modules}/.bin/esbuild ${viewer_dir}/src/main.js --bundle --minify --format=iife
          --target=es2020 --log-level=warning --outfile=${viewer_bundle}
  DEPENDS ${viewer_sources} ${viewer_modules}/.package-lock.json
  COMMENT "Bundling the replay viewer (esbuild)")
mloco_embed(mloco_apps replay_viewer_js ${viewer_bundle})

# The real-browser test: a synthetic recording -> `mloco replay --html` -> headless Chromium.
add_executable(mloco_replay_fixture tests/browser/make_fixture.cpp)
target_link_libraries(mloco_replay_fixture PRIVATE mloco::world)
add_test(NAME browser_replay
  COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/browser/replay_test.cjs
          --mloco $<TARGET_FILE:mloco> --fixture $<TARGET_FILE:mloco_replay_fixture>
          --modules ${viewer_modules} --out ${CMAKE_BINARY_DIR}/browser_test)
set_tests_properties(browser_replay PROPERTIES TIMEOUT 300)
