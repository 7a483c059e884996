# The library as layers that only point down (docs/ARCHITECTURE.md, "Layers").
#
# fragsim_layer(NAME [BELOW layer...] [SOURCES file...] [LIBS target...] [PUBLIC_LIBS target...])
#
# makes the target fragsim_NAME from src/NAME/*.cpp and SOURCES (an INTERFACE target when the layer is
# headers only). Its sources see, as include root, a folder of the build tree that holds a
# link to src/NAME and to each layer listed in BELOW, and nothing else: an #include of a
# layer above (or beside) it names a file that does not exist there, and the build fails.
# BELOW lists every layer the layer may include, the indirect ones too, since a header it
# includes may include their headers in turn. The public headers are split the same way
# (include/fragsim/NAME/): the second include root of the layer, in the same build folder,
# holds include/fragsim/ with a link to the public folder of NAME and of each layer of
# BELOW, so a public header of a layer above is not found either. A layer passes that root
# on to the layers above it; only fragsim_lib, for the command, the tests and a program
# that embeds the engine, sees the whole of include/.
function(fragsim_layer name)
  cmake_parse_arguments(L "" "" "BELOW;SOURCES;LIBS;PUBLIC_LIBS" ${ARGN})
  set(root ${CMAKE_BINARY_DIR}/layers/${name})
  file(MAKE_DIRECTORY ${root})
  set(public ${root}/public)
  file(MAKE_DIRECTORY ${public}/fragsim)
  foreach(layer ${name} ${L_BELOW})
    if(NOT IS_SYMLINK ${root}/${layer})
      file(CREATE_LINK ${CMAKE_SOURCE_DIR}/src/${layer} ${root}/${layer} SYMBOLIC)
    endif()
    if(IS_DIRECTORY ${CMAKE_SOURCE_DIR}/include/fragsim/${layer} AND NOT IS_SYMLINK ${public}/fragsim/${layer})
      file(CREATE_LINK ${CMAKE_SOURCE_DIR}/include/fragsim/${layer} ${public}/fragsim/${layer} SYMBOLIC)
    endif()
  endforeach()
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  list(APPEND sources ${L_SOURCES})
  set(target fragsim_${name})
  if(sources)
    add_library(${target} STATIC ${sources})
    target_include_directories(${target} PRIVATE ${root})
    target_include_directories(${target} PUBLIC ${public})
    foreach(layer ${L_BELOW})
      target_link_libraries(${target} PUBLIC fragsim_${layer})
    endforeach()
    target_link_libraries(${target} PRIVATE ${L_LIBS} PUBLIC ${L_PUBLIC_LIBS})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${public})
    foreach(layer ${L_BELOW})
      target_link_libraries(${target} INTERFACE fragsim_${layer})
    endforeach()
    target_link_libraries(${target} INTERFACE ${L_LIBS} ${L_PUBLIC_LIBS})
  endif()
endfunction()
