# A project that uses an installed fragsim, as another project would: it finds the
# package and builds examples/embed.cpp against it. Run by the test
# Install.FindPackageBuildsTheEmbedExample (cmake/install.cmake), with
#   -DCMAKE_PREFIX_PATH=<prefix> -DFRAGSIM_EXAMPLES=<source>/examples
# and, to be sure the package came from that prefix, -DFRAGSIM_EXPECTED_PREFIX=<prefix>.
cmake_minimum_required(VERSION 3.25)
project(fragsim_install_test LANGUAGES CXX)

set(CMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY ON)
find_package(fragsim 0.1 REQUIRED)
message(STATUS "fragsim found in ${fragsim_DIR} (version ${fragsim_VERSION})")
if(FRAGSIM_EXPECTED_PREFIX)
  cmake_path(IS_PREFIX FRAGSIM_EXPECTED_PREFIX "${fragsim_DIR}" NORMALIZE from_prefix)
  if(NOT from_prefix)
    message(FATAL_ERROR "fragsim was found in ${fragsim_DIR}, not under ${FRAGSIM_EXPECTED_PREFIX}")
  endif()
endif()
if(NOT FRAGSIM_EXAMPLES)
  message(FATAL_ERROR "-DFRAGSIM_EXAMPLES=<fragsim's examples folder> is missing")
endif()

add_executable(embed ${FRAGSIM_EXAMPLES}/embed.cpp)
target_link_libraries(embed PRIVATE fragsim::fragsim)
