# The man pages of the command, made by help2man from its own --help and --version text
# (run by cmake/install.cmake after the command is built; cmake -P mode):
#
#   cmake -DFRAGSIM=<path of fragsim> -DHELP2MAN=<path of help2man> -DOUT=<folder> -P manpages.cmake
#
# writes OUT/fragsim.1 from `fragsim --help`, and OUT/fragsim-NAME.1 from
# `fragsim NAME --help` for each subcommand that `fragsim --help` lists; and, with or without
# help2man (-DHELP2MAN= empty), OUT/fragsim-config.5, the configuration reference, from
# `fragsim config-reference --man` (the key table of src/config/config.cpp, as the markdown
# reference). The command is run as plain `fragsim` (its folder first on PATH), so the pages'
# usage lines do not name the build tree.
foreach(var FRAGSIM OUT)
  if(NOT ${var})
    message(FATAL_ERROR "manpages.cmake: -D${var}=... is missing")
  endif()
endforeach()
get_filename_component(bin_dir "${FRAGSIM}" DIRECTORY)
set(ENV{PATH} "${bin_dir}:$ENV{PATH}")
set(ENV{LC_ALL} C)
set(ENV{COLUMNS} 80)

function(fragsim_output out)
  execute_process(COMMAND fragsim ${ARGN} OUTPUT_VARIABLE text ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "manpages.cmake: `fragsim ${ARGN}` failed (${rc}): ${err}")
  endif()
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# help2man PAGE: the version text, the one-line description for the NAME section, what
# to run for --help (a subcommand is "fragsim NAME": help2man runs it through the shell),
# and a help2man include file (extra sections).
function(fragsim_page page version description program include)
  execute_process(
    COMMAND "${HELP2MAN}" --no-info --section=1 "--manual=User Commands"
            "--source=fragsim ${version}" "--version-string=${page} ${version}" "--name=${description}"
            "--include=${include}" "--output=${OUT}/${page}.1" "${program}"
    RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "manpages.cmake: help2man failed for ${page} (${rc}): ${err}")
  endif()
  # help2man fills an indented block into one paragraph; a block of example command lines
  # (each starting with "fragsim ") keeps its lines: .nf ... .fi around them.
  # (As a CMake list of lines: ";" and brackets, which lists treat specially, as tokens.)
  file(READ "${OUT}/${page}.1" text)
  string(REPLACE ";" "@SEMICOLON@" text "${text}")
  string(REPLACE "[" "@LBRACKET@" text "${text}")
  string(REPLACE "]" "@RBRACKET@" text "${text}")
  string(REGEX REPLACE "\n$" "" text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(roff "")
  set(state "")  # "ip": after .IP; "nf": inside a kept block
  foreach(line IN LISTS lines)
    if(state STREQUAL "ip" AND line MATCHES "^fragsim ")
      string(APPEND roff ".nf\n")
      set(state "nf")
    elseif(state STREQUAL "nf" AND line MATCHES "^\\.")
      string(APPEND roff ".fi\n")
      set(state "")
    elseif(state STREQUAL "ip")
      set(state "")
    endif()
    if(line STREQUAL ".IP")
      set(state "ip")
    endif()
    string(APPEND roff "${line}\n")
  endforeach()
  if(state STREQUAL "nf")
    string(APPEND roff ".fi\n")
  endif()
  string(REPLACE "@SEMICOLON@" ";" roff "${roff}")
  string(REPLACE "@LBRACKET@" "[" roff "${roff}")
  string(REPLACE "@RBRACKET@" "]" roff "${roff}")
  file(WRITE "${OUT}/${page}.1" "${roff}")
endfunction()

fragsim_output(version_text --version)
string(STRIP "${version_text}" version_text)
string(REGEX REPLACE "^fragsim +" "" version "${version_text}")
fragsim_output(help --help)

file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

# fragsim-config(5): the configuration reference, from the key table.
fragsim_output(config_page config-reference --man)
if(NOT config_page MATCHES "^\\.TH FRAGSIM-CONFIG 5 ")
  message(FATAL_ERROR "manpages.cmake: `fragsim config-reference --man` did not give a man page")
endif()
file(WRITE "${OUT}/fragsim-config.5" "${config_page}")
if(NOT HELP2MAN)
  message(STATUS "man pages (${version}): fragsim-config (5) only: help2man not found")
  return()
endif()

# The subcommands: the lines of the "Subcommands:" block that start with two spaces and a
# name (";" and "[" as tokens first: CMake lists treat them specially).
string(REGEX MATCH "\nSubcommands:\n.*" block "${help}")
string(REGEX REPLACE "[][;]" "_" block "${block}")
string(REPLACE "\n" ";" lines "${block}")
set(subs "")
foreach(line IN LISTS lines)
  if(line MATCHES "^  ([a-z][a-z0-9-]*)( |$)")
    list(APPEND subs ${CMAKE_MATCH_1})
  endif()
endforeach()

# Each page ends with a SEE ALSO section: the main page lists every subcommand's page,
# and each subcommand's page names the main page.
set(see_main "[SEE ALSO]\n.ad l\n")  # left-aligned: the names are long
set(sep "")
foreach(sub IN LISTS subs)
  string(APPEND see_main "${sep}.BR \\%fragsim-${sub} (1)")  # \% no hyphenation
  set(sep ",\n")
endforeach()
string(APPEND see_main ",\n.BR \\%fragsim-config (5)")
file(WRITE "${OUT}/.see-also-main" "${see_main}\n")
file(WRITE "${OUT}/.see-also-sub" "[SEE ALSO]\n.BR fragsim (1),\n.BR fragsim-config (5)\n")

# The main page: its description is the first line of --help, less the leading "fragsim: ".
string(REGEX MATCH "^[^\n]*" first "${help}")
string(REGEX REPLACE "^fragsim: *" "" first "${first}")
string(REGEX REPLACE "[ .]+$" "" first "${first}")
fragsim_page(fragsim "${version}" "${first}" fragsim "${OUT}/.see-also-main")
set(pages fragsim)
foreach(sub IN LISTS subs)
  fragsim_output(sub_help ${sub} --help)
  string(REGEX MATCH "^[^\n]*" sub_first "${sub_help}")
  string(REGEX REPLACE "[ .]+$" "" sub_first "${sub_first}")
  fragsim_page(fragsim-${sub} "${version}" "${sub_first}" "fragsim ${sub}" "${OUT}/.see-also-sub")
  list(APPEND pages fragsim-${sub})
endforeach()
file(REMOVE "${OUT}/.see-also-main" "${OUT}/.see-also-sub")
message(STATUS "man pages (${version}): ${pages}, fragsim-config (5)")
