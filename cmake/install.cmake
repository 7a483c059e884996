# What `cmake --install` puts in place, for other projects and for a .deb (docs/INSTALL.md):
#
#   lib/libfragsim.so            the library: every layer in one shared library
#   include/fragsim/*.hpp        the public headers
#   bin/fragsim                  the command
#   share/man/man1/fragsim*.1    its man pages, made by help2man from --help
#   share/man/man5/fragsim-config.5  the configuration reference, from the key table
#   share/doc/fragsim/           README.md, docs/*.md (which the pages and messages name)
#   share/doc/fragsim/examples/  reference.toml and embed.cpp
#   lib/cmake/fragsim/           the CMake package: find_package(fragsim), fragsim::fragsim
#
# and `cpack` in the build folder makes the .deb. Included last by CMakeLists.txt.
#
# One shared library rather than the static layers: a program that links it needs only
# what the public headers include (nlohmann_json, header only); CGAL, GMP, MPFR,
# toml++, cairo, SQLite and MPI stay private to libfragsim.so, so neither the CMake
# package nor a program built on it has to find them. The command itself keeps linking
# the static layers, as before: it runs without the library on the loader's path.
if(FRAGSIM_FUZZ)
  return()  # fuzz builds instrument every object for libFuzzer; nothing there to install
endif()
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The layer targets, found by following fragsim_lib's links down (a new layer joins by itself).
set(fragsim_layer_targets "")
set(todo fragsim_lib)
while(todo)
  list(POP_FRONT todo t)
  if(t IN_LIST fragsim_layer_targets OR NOT t MATCHES "^fragsim_" OR NOT TARGET ${t})
    continue()
  endif()
  list(APPEND fragsim_layer_targets ${t})
  get_target_property(type ${t} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    get_target_property(links ${t} INTERFACE_LINK_LIBRARIES)
  else()
    get_target_property(links ${t} LINK_LIBRARIES)
  endif()
  if(links)
    list(APPEND todo ${links})
  endif()
endwhile()

# libfragsim.so: the objects of every static layer, which must be position-independent
# for it, with the flags cmake/python.cmake gives them for the Python module
# (-fno-semantic-interposition: calls within the library stay direct and inlinable), so
# the objects are the same with the module or without it. The static layers are linked
# too, PRIVATE, for their own dependencies (CGAL, toml++, cairo, SQLite, MPI); their
# objects are all there already, so the linker takes nothing else from them.
add_library(fragsim_shared SHARED)
add_library(fragsim::fragsim ALIAS fragsim_shared)
foreach(t IN LISTS fragsim_layer_targets)
  get_target_property(type ${t} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    set_target_properties(${t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${t} PRIVATE -fno-semantic-interposition)
    target_sources(fragsim_shared PRIVATE $<TARGET_OBJECTS:${t}>)
  endif()
endforeach()
target_link_libraries(fragsim_shared PRIVATE fragsim_lib PUBLIC nlohmann_json::nlohmann_json)
target_include_directories(fragsim_shared PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(fragsim_shared PUBLIC cxx_std_20)
# The ABI may change with every 0.x release: the soname carries major.minor (libfragsim.so.0.1).
set_target_properties(fragsim_shared PROPERTIES
  OUTPUT_NAME fragsim EXPORT_NAME fragsim
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
if(NOT FRAGSIM_SANITIZE)
  target_link_options(fragsim_shared PRIVATE LINKER:--no-undefined)  # every symbol resolved at link time
endif()

install(TARGETS fragsim_shared EXPORT fragsimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT devel)
install(TARGETS fragsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
# The whole folder, so that a header added to include/fragsim/ is installed with the rest.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/fragsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  COMPONENT devel FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_SOURCE_DIR}/examples/reference.toml ${PROJECT_SOURCE_DIR}/examples/embed.cpp
  DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples COMPONENT runtime)
# The documents that the man pages, the key table's notes and the messages name (README.md,
# docs/MATERIAL.md, docs/STUDY.md, ...); not the published results under docs/results/.
file(GLOB fragsim_docs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
install(FILES ${fragsim_docs} DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs COMPONENT runtime)

set(fragsim_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/fragsim)
install(EXPORT fragsimTargets NAMESPACE fragsim:: DESTINATION ${fragsim_cmake_dir} COMPONENT devel)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fragsimConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fragsimConfig.cmake INSTALL_DESTINATION ${fragsim_cmake_dir})
# 0.x: a program built against 0.1 accepts any 0.1.z, not 0.2.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fragsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fragsimConfig.cmake ${PROJECT_BINARY_DIR}/fragsimConfigVersion.cmake
  DESTINATION ${fragsim_cmake_dir} COMPONENT devel)

# The man pages, from the text of `fragsim --help` and of each `fragsim SUBCOMMAND --help`
# (help2man), and fragsim-config(5) from `fragsim config-reference --man`, the key table
# (cmake/manpages.cmake), remade whenever the command is. Not in sanitizer builds, which
# are not for installing (and whose command reports MPI's leaks without tests/sanitizers/).
find_program(HELP2MAN_EXECUTABLE help2man)
if(FRAGSIM_SANITIZE)
  set(HELP2MAN_EXECUTABLE "")
endif()
if(NOT FRAGSIM_SANITIZE)
  if(NOT HELP2MAN_EXECUTABLE)
    message(STATUS "fragsim: help2man not found: no man pages of the commands, only fragsim-config(5) "
                   "(install help2man; scripts/setup.sh does)")
  endif()
  set(fragsim_man_dir ${PROJECT_BINARY_DIR}/man)
  add_custom_command(OUTPUT ${fragsim_man_dir}/fragsim-config.5
    COMMAND ${CMAKE_COMMAND} -DFRAGSIM=$<TARGET_FILE:fragsim> -DHELP2MAN=${HELP2MAN_EXECUTABLE}
            -DOUT=${fragsim_man_dir} -P ${PROJECT_SOURCE_DIR}/cmake/manpages.cmake
    DEPENDS fragsim ${PROJECT_SOURCE_DIR}/cmake/manpages.cmake
    COMMENT "Generating the man pages" VERBATIM)
  add_custom_target(fragsim_man ALL DEPENDS ${fragsim_man_dir}/fragsim-config.5)
  install(DIRECTORY ${fragsim_man_dir}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1
    COMPONENT runtime FILES_MATCHING PATTERN "*.1")
  install(FILES ${fragsim_man_dir}/fragsim-config.5 DESTINATION ${CMAKE_INSTALL_MANDIR}/man5 COMPONENT runtime)
endif()

# The .deb: `cpack` in the build folder (after the build) writes fragsim_<version>-1_<arch>.deb,
# one package holding every component (the Python module too, when it is built).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME fragsim)
set(CPACK_PACKAGE_VENDOR "fragsim")
set(CPACK_PACKAGE_CONTACT "fragsim developers <fragsim@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "impact fragmentation of brittle discs (the 2-d discrete element model of Kun and Herrmann)")
set(CPACK_PACKAGE_DESCRIPTION
  "The fragsim command runs collisions of two discs and damage-to-fragmentation studies; the\
 library libfragsim.so, its headers and CMake package (find_package(fragsim)) embed the engine.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The shared libraries the command and libfragsim.so load, as dpkg-shlibdeps (dpkg-dev) finds them;
# gnuplot draws the study report; the headers include nlohmann/json.hpp.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "gnuplot-nox | gnuplot")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "nlohmann-json3-dev")
set(CPACK_SOURCE_GENERATOR TGZ)
set(CPACK_SOURCE_IGNORE_FILES "/\\\\.git/" "/build/" "/build-[^/]*/")
# At the end of CMakeLists.txt, once cmake/python.cmake has said whether the Python module
# is built: its extension is built for one Python 3.x and imports numpy (docs/PYTHON.md).
function(fragsim_cpack)
  if(TARGET fragsim_python AND DEFINED Python3_VERSION_MINOR)
    math(EXPR next "${Python3_VERSION_MINOR} + 1")
    string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS
      ", python3 (>= 3.${Python3_VERSION_MINOR}), python3 (<< 3.${next}), python3-numpy")
    string(APPEND CPACK_DEBIAN_PACKAGE_RECOMMENDS ", python3-pandas")
  endif()
  include(CPack)
endfunction()
cmake_language(DEFER CALL fragsim_cpack)

# The test of the install: the build, installed into a prefix under the build folder (no
# rebuild: `cmake --install` copies what the build made), then a separate project
# (tests/install/) that finds it with find_package(fragsim) and builds examples/embed.cpp
# against the installed tree alone, run on a small collision. Not in sanitizer builds: a
# program built without the sanitizers cannot load a library built with them.
if(FRAGSIM_BUILD_TESTS AND NOT FRAGSIM_SANITIZE)
  set(root ${PROJECT_BINARY_DIR}/install-test)
  set(prefix ${root}/prefix)
  # (keep_manifest.sh: the build's install_manifest.txt stays that of the last real install.)
  set(keep_manifest sh ${PROJECT_SOURCE_DIR}/tests/install/keep_manifest.sh ${PROJECT_BINARY_DIR})
  add_test(NAME Install.IntoATemporaryPrefix
    COMMAND ${keep_manifest} sh -c "rm -rf \"$1\" && \"$2\" --install \"$3\" --prefix \"$4\""
            sh ${root} ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${prefix})
  set_tests_properties(Install.IntoATemporaryPrefix PROPERTIES
    FIXTURES_SETUP FragsimInstalled RESOURCE_LOCK FragsimInstallManifest TIMEOUT 120)

  # (Through sh: ctest looks for a test's program when it lists the tests, before the install.)
  add_test(NAME Install.CommandRunsFromThePrefix
    COMMAND sh -c "exec \"$1\" --version" sh ${prefix}/${CMAKE_INSTALL_BINDIR}/fragsim)
  set_tests_properties(Install.CommandRunsFromThePrefix PROPERTIES
    FIXTURES_REQUIRED FragsimInstalled PASS_REGULAR_EXPRESSION "^fragsim ${PROJECT_VERSION}")
  if(HELP2MAN_EXECUTABLE)
    add_test(NAME Install.ManPagesInThePrefix
      COMMAND ${CMAKE_COMMAND} -E cat ${prefix}/${CMAKE_INSTALL_MANDIR}/man1/fragsim.1
                                      ${prefix}/${CMAKE_INSTALL_MANDIR}/man1/fragsim-run.1)
    set_tests_properties(Install.ManPagesInThePrefix PROPERTIES
      FIXTURES_REQUIRED FragsimInstalled
      PASS_REGULAR_EXPRESSION "\\.TH FRAGSIM .*fragsim-config \\(5\\).*\\.TH FRAGSIM-RUN .*fragsim-config \\(5\\)")
  endif()
  # fragsim-config(5): installed, generated from the key table (an entry for every key of
  # `fragsim config-reference`, the markdown made from the same table), and readable by man
  # (through sh: ctest looks for a test's program when it lists the tests, before the install).
  add_test(NAME Install.ConfigManPageInThePrefix
    COMMAND sh -c [[
      page=$1/fragsim-config.5; bin=$2
      test -s "$page" || { echo "missing: $page"; exit 1; }
      head -1 "$page"
      keys=$("$bin" config-reference | grep -c '^| `'); entries=$(grep -c '^\.TP$' "$page")
      for k in $("$bin" config-reference | sed -n 's/^| `[a-z_]*\.\([A-Za-z_0-9]*\)`.*/\1/p'); do
        grep -qx "\.B $k" "$page" || echo "no entry for $k"
      done
      echo "keys $keys, entries $entries"; test "$keys" -gt 0 && test "$keys" = "$entries" && echo "every key has its entry"
      if command -v man > /dev/null; then MANWIDTH=100 man -l "$page" 2>&1 | grep -m1 'lattice constant'; fi]]
      sh ${prefix}/${CMAKE_INSTALL_MANDIR}/man5 ${prefix}/${CMAKE_INSTALL_BINDIR}/fragsim)
  set_tests_properties(Install.ConfigManPageInThePrefix PROPERTIES
    FIXTURES_REQUIRED FragsimInstalled
    PASS_REGULAR_EXPRESSION "^\\.TH FRAGSIM-CONFIG 5 .*every key has its entry"
    FAIL_REGULAR_EXPRESSION "no entry for")
  add_test(NAME Install.DocumentsInThePrefix
    COMMAND ${CMAKE_COMMAND} -E cat ${prefix}/${CMAKE_INSTALL_DOCDIR}/README.md
                                    ${prefix}/${CMAKE_INSTALL_DOCDIR}/docs/MATERIAL.md)
  set_tests_properties(Install.DocumentsInThePrefix PROPERTIES
    FIXTURES_REQUIRED FragsimInstalled PASS_REGULAR_EXPRESSION "^# fragsim\n.*# ")

  set(options -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} -DFRAGSIM_EXPECTED_PREFIX=${prefix}
              -DFRAGSIM_EXAMPLES=${PROJECT_SOURCE_DIR}/examples -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
  if(CMAKE_CXX_COMPILER_LAUNCHER)
    list(APPEND options -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
  endif()
  add_test(NAME Install.FindPackageBuildsTheEmbedExample
    COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${PROJECT_SOURCE_DIR}/tests/install ${root}/build
            --build-generator ${CMAKE_GENERATOR} --build-makeprogram ${CMAKE_MAKE_PROGRAM}
            --build-options ${options}
            --test-command embed ${prefix}/${CMAKE_INSTALL_DOCDIR}/examples/reference.toml ${root}/embed_out
                           collision.R_A=3 collision.v0=1500)
  set_tests_properties(Install.FindPackageBuildsTheEmbedExample PROPERTIES
    FIXTURES_REQUIRED FragsimInstalled TIMEOUT 300
    PASS_REGULAR_EXPRESSION "fragsim found in .*ended by \"relaxed\".*fragments.*wrote")

  # The .deb, made by cpack into a folder of its own (about 10 s: an install, strip,
  # dpkg-shlibdeps), holds the command, library, headers, CMake package and man page.
  find_program(DPKG_SHLIBDEPS_EXECUTABLE dpkg-shlibdeps)
  find_program(DPKG_DEB_EXECUTABLE dpkg-deb)
  if(DPKG_SHLIBDEPS_EXECUTABLE AND DPKG_DEB_EXECUTABLE)
    set(expected usr/bin/fragsim usr/include/fragsim/run/run.hpp usr/lib/libfragsim.so.${PROJECT_VERSION}
                 usr/lib/cmake/fragsim/fragsimConfig.cmake usr/lib/cmake/fragsim/fragsimTargets.cmake)
    list(APPEND expected usr/share/man/man5/fragsim-config.5 usr/share/doc/fragsim/README.md
                         usr/share/doc/fragsim/docs/STUDY.md)
    if(HELP2MAN_EXECUTABLE)
      list(APPEND expected usr/share/man/man1/fragsim.1)
    endif()
    add_test(NAME Install.DebPackageHoldsEverything
      COMMAND sh -c [[
        set -e; keep=$1; build=$2; out=$3; shift 3
        rm -rf "$out"; cd "$build"
        sh "$keep" "$build" cpack -G DEB -B "$out" >"$out.log" 2>&1 || { cat "$out.log"; exit 1; }
        deb=$(ls "$out"/fragsim_*.deb); dpkg-deb -I "$deb" | grep -E "Package|Version|Depends"
        dpkg-deb -c "$deb" >"$out.contents"
        for f in "$@"; do grep -q " \./$f\( \|$\)" "$out.contents" || { echo "missing from the .deb: $f"; exit 1; }; done
        echo "the .deb holds all $# files checked: $deb"]]
        sh ${PROJECT_SOURCE_DIR}/tests/install/keep_manifest.sh ${PROJECT_BINARY_DIR} ${root}-deb ${expected})
    set_tests_properties(Install.DebPackageHoldsEverything PROPERTIES TIMEOUT 180
      RESOURCE_LOCK FragsimInstallManifest
      PASS_REGULAR_EXPRESSION "the \\.deb holds all")
  endif()
endif()
