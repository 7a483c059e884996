cmake_minimum_required(VERSION 3.25)
project(fragsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(FRAGSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FRAGSIM_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(FRAGSIM_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(FRAGSIM_MPI "Distribute studies over MPI ranks when an MPI library is found" ON)
option(FRAGSIM_FUZZ "Build the libFuzzer targets of fuzz/ (Clang only; with ASan and UBSan)" OFF)

# Reproducible floating point: no fused multiply-add contraction anywhere.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -ffp-contract=off)
if(FRAGSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FRAGSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FRAGSIM_FUZZ needs Clang (libFuzzer): configure with the fuzz preset, or -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Every object is instrumented for coverage and checked by the sanitizers; only the
  # fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(CGAL REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# The passes of one step run on several threads (run.threads) with OpenMP: gcc's libgomp, or
# Clang's libomp when it is installed. Without it the step runs on one thread, results unchanged.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  set(FRAGSIM_OPENMP OpenMP::OpenMP_CXX)
else()
  message(STATUS "fragsim: built WITHOUT OpenMP: one run uses one thread")
  set(FRAGSIM_OPENMP "")
  add_compile_options(-Wno-unknown-pragmas)
endif()

if(FRAGSIM_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  message(STATUS "fragsim: MPI found (${MPI_CXX_LIBRARY_VERSION_STRING}): studies run under mpirun")
else()
  message(STATUS "fragsim: built WITHOUT MPI: studies use the threads of one machine (install libopenmpi-dev for MPI)")
endif()

# Code version recorded in every output: project version plus git commit when available.
execute_process(COMMAND git describe --always --dirty --abbrev=12
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE FRAGSIM_GIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT FRAGSIM_GIT)
  set(FRAGSIM_GIT "unknown")
endif()
configure_file(src/base/version.cpp.in ${CMAKE_BINARY_DIR}/generated/version.cpp @ONLY)

# The report's CSS, embedded at build time: src/report/report.css becomes the char
# array of generated/report_css.inc (re-generated when the CSS changes), included by
# src/report/page.cpp.
include(cmake/embed_text.cmake)
embed_text(src/report/report.css ${CMAKE_BINARY_DIR}/generated/report_css.inc kReportCss)
# The run viewer's template (src/io/viewer/), embedded the same way into src/io/viewer.cpp.
set(FRAGSIM_VIEWER_INC ${CMAKE_BINARY_DIR}/generated/viewer_html.inc ${CMAKE_BINARY_DIR}/generated/viewer_js.inc
    ${CMAKE_BINARY_DIR}/generated/viewer_css.inc)
embed_text(src/io/viewer/viewer.html ${CMAKE_BINARY_DIR}/generated/viewer_html.inc kViewerHtml)
embed_text(src/io/viewer/viewer.js ${CMAKE_BINARY_DIR}/generated/viewer_js.inc kViewerJs)
embed_text(src/io/viewer/viewer.css ${CMAKE_BINARY_DIR}/generated/viewer_css.inc kViewerCss)

# The library, one target per layer; each layer sees only the layers below it
# (docs/ARCHITECTURE.md, "Layers"), so an #include that points up fails to build.
include(cmake/layers.cmake)
fragsim_layer(base SOURCES ${CMAKE_BINARY_DIR}/generated/version.cpp PUBLIC_LIBS nlohmann_json::nlohmann_json)
fragsim_layer(config BELOW base LIBS tomlplusplus::tomlplusplus)
fragsim_layer(geometry BELOW base LIBS CGAL::CGAL)
fragsim_layer(fracture BELOW base)
fragsim_layer(dynamics BELOW geometry fracture base LIBS ${FRAGSIM_OPENMP})
fragsim_layer(analysis BELOW base)
fragsim_layer(setup BELOW dynamics geometry fracture config base)
fragsim_layer(run BELOW setup dynamics geometry fracture analysis config base)
fragsim_layer(io BELOW config base SOURCES ${FRAGSIM_VIEWER_INC} LIBS PkgConfig::CAIRO)
target_include_directories(fragsim_io PRIVATE ${CMAKE_BINARY_DIR}/generated)
# The study's report (index.html, gnuplot figures) from analysis.json and the data files:
# above analysis, whose results it shows, and io, whose markup and pictures it uses.
fragsim_layer(report BELOW analysis io config base SOURCES ${CMAKE_BINARY_DIR}/generated/report_css.inc)
target_include_directories(fragsim_report PRIVATE ${CMAKE_BINARY_DIR}/generated)
# The outputs of a run (its summary, files and pictures) and its resource estimate: above
# setup, which they ask for what depends on the set-up (its title, the bodies' extent).
fragsim_layer(output BELOW run setup dynamics geometry fracture analysis io config base)
fragsim_layer(study BELOW run analysis report output io config fracture base LIBS SQLite::SQLite3)
if(MPI_CXX_FOUND)
  target_link_libraries(fragsim_study PUBLIC MPI::MPI_CXX)
  target_compile_definitions(fragsim_study PUBLIC FRAGSIM_HAVE_MPI=1)
endif()
# CGAL's default kernel needs exact predicates; keep its headers out of our warnings.
set_source_files_properties(src/geometry/voronoi.cpp PROPERTIES COMPILE_OPTIONS "-Wno-conversion;-Wno-shadow")
# Everything, for the command line, the tests, the benchmarks and the fuzz targets.
add_library(fragsim_lib INTERFACE)
target_link_libraries(fragsim_lib INTERFACE fragsim_study)
target_include_directories(fragsim_lib INTERFACE ${CMAKE_SOURCE_DIR}/include)

# The command line sees the public headers alone (include/, through fragsim_lib), as a
# program that embeds the engine would: an #include of src/ fails to build.
add_executable(fragsim apps/fragsim/main.cpp)
target_link_libraries(fragsim PRIVATE fragsim_lib CLI11::CLI11)

if(FRAGSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE FRAGSIM_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  add_executable(fragsim_tests ${FRAGSIM_TEST_SOURCES})
  target_link_libraries(fragsim_tests PRIVATE fragsim_lib GTest::gmock GTest::gtest GTest::gtest_main)
  target_include_directories(fragsim_tests PRIVATE src tests)
  target_compile_definitions(fragsim_tests PRIVATE
    FRAGSIM_BINARY="$<TARGET_FILE:fragsim>" FRAGSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(fragsim_tests fragsim)
  # The layering holds: a file of the analysis layer that includes the engine, or the
  # public header of a layer above, does not compile, and the same compile of a file that
  # stays in its layer does (the control).
  foreach(probe points_up public_up points_down)
    add_test(NAME Layers.AnalysisCannotIncludeTheEngine.${probe}
      COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${CMAKE_BINARY_DIR}/layers/analysis
              -I${CMAKE_BINARY_DIR}/layers/analysis/public ${CMAKE_SOURCE_DIR}/tests/layers/${probe}.cc)
  endforeach()
  set_tests_properties(Layers.AnalysisCannotIncludeTheEngine.points_up PROPERTIES
    PASS_REGULAR_EXPRESSION "dynamics/world.hpp: No such file or directory")
  set_tests_properties(Layers.AnalysisCannotIncludeTheEngine.public_up PROPERTIES
    PASS_REGULAR_EXPRESSION "fragsim/run/run.hpp: No such file or directory")
  # examples/embed.cpp sees the public headers alone (include/), as a program that
  # embeds the engine would; the test runs it on a small collision.
  add_executable(fragsim_embed_example examples/embed.cpp)
  target_link_libraries(fragsim_embed_example PRIVATE fragsim_lib)
  add_test(NAME Example.EmbedRunsACollision
    COMMAND fragsim_embed_example ${CMAKE_SOURCE_DIR}/examples/reference.toml ${CMAKE_BINARY_DIR}/embed_out
            collision.R_A=3 collision.v0=1500)
  set_tests_properties(Example.EmbedRunsACollision PROPERTIES
    PASS_REGULAR_EXPRESSION "ended by \"relaxed\".*fragments.*wrote")
  # The run's ParaView and OVITO files read by readers that are not fragsim's: VTK's XML
  # reader and ASE's extended XYZ reader (Debian's python3-vtk9 and python3-ase, for Debian's
  # python3), and a strict parser of LAMMPS's dump local format (tests/io/foreign_readers.py).
  find_program(FRAGSIM_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(FRAGSIM_SYSTEM_PYTHON)
    add_test(NAME Io.ForeignReadersReadTheRunFiles
      COMMAND ${FRAGSIM_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/tests/io/foreign_readers.py $<TARGET_FILE:fragsim>
              ${CMAKE_BINARY_DIR}/foreign_readers)
    set_tests_properties(Io.ForeignReadersReadTheRunFiles PROPERTIES TIMEOUT 300)
  endif()
  # fragsim run killed at random moments and resumed (--resume) writes what the run that was
  # never stopped writes, bit for bit (tests/run/resume_after_kill.py).
  if(FRAGSIM_SYSTEM_PYTHON)
    add_test(NAME Run.ResumedAfterRandomKillsWritesTheSameFiles
      COMMAND ${FRAGSIM_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/tests/run/resume_after_kill.py $<TARGET_FILE:fragsim>
              ${CMAKE_BINARY_DIR}/resume_after_kill 4 1)
    set_tests_properties(Run.ResumedAfterRandomKillsWritesTheSameFiles PROPERTIES TIMEOUT 300)
  endif()
  # A study under mpirun whose ranks are SIGKILLed at random (rank 0 or a worker: MPI ends the
  # job) and relaunched ends with the store of a study never stopped: no event lost, none
  # repeated (scripts/kill_campaign.py --mpirun; docs/CLUSTER.md).
  find_program(FRAGSIM_MPIRUN NAMES mpirun)
  if(FRAGSIM_SYSTEM_PYTHON AND MPI_CXX_FOUND AND FRAGSIM_MPIRUN)
    add_test(NAME Study.MpiJobKilledAtARankResumesWithoutLossOrRepeat
      COMMAND ${FRAGSIM_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/kill_campaign.py --mpirun 3 --small --kills 4
              --report-kills 0 --seed 3 --binary $<TARGET_FILE:fragsim>)
    set_tests_properties(Study.MpiJobKilledAtARankResumesWithoutLossOrRepeat PROPERTIES TIMEOUT 120
      PASS_REGULAR_EXPRESSION "kill campaign: PASSED")
  endif()
  include(GoogleTest)  # the discovery is at the end, with the environment of every test
  include(cmake/viewer_test.cmake)  # the viewer in headless Chromium
endif()

if(FRAGSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB FRAGSIM_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  add_executable(fragsim_bench ${FRAGSIM_BENCH_SOURCES})
  target_link_libraries(fragsim_bench PRIVATE fragsim_lib benchmark::benchmark benchmark::benchmark_main)
  target_include_directories(fragsim_bench PRIVATE src)
endif()

if(FRAGSIM_FUZZ)
  file(GLOB FRAGSIM_FUZZ_SOURCES CONFIGURE_DEPENDS fuzz/fuzz_*.cpp)
  foreach(src ${FRAGSIM_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE fragsim_lib)
    target_include_directories(${name} PRIVATE src)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# Install: libfragsim.so, headers, command, man pages, CMake package, .deb (docs/INSTALL.md).
include(cmake/install.cmake)

# The Python module fragsim (pybind11; docs/PYTHON.md): FRAGSIM_PYTHON, on when found.
include(cmake/python.cmake)

# ctest -j N runs N tests at once on N cores: a test whose run took every core as well would
# make OpenMP's threads wait for each other across processes (a 3 s test took 75 s to more
# than 900 s on 2 cores). Every test therefore runs with OMP_NUM_THREADS=1, the ceiling of
# run.threads = 0 (src/dynamics/threads.hpp); a test of threads asks for them by run.threads.
if(FRAGSIM_BUILD_TESTS)
  gtest_discover_tests(fragsim_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT OMP_NUM_THREADS=1)
  get_property(fragsim_all_tests DIRECTORY PROPERTY TESTS)
  if(fragsim_all_tests)
    set_property(TEST ${fragsim_all_tests} APPEND PROPERTY ENVIRONMENT OMP_NUM_THREADS=1)
  endif()
endif()
