# The run viewer (viewer.html) in headless Chromium: tests/viewer/check_viewer.py runs a
# small collision with snapshots, opens its viewer.html and checks that it loads without
# a console error, that two slider positions draw different pictures and that the page
# stays within its size budget (docs/VIEWER.md). Skipped (not failed) when Python 3 or
# Chromium is missing; scripts/setup.sh installs both.
if(EXISTS /usr/bin/python3)  # the system's Python (no site packages needed), not a shim
  set(FRAGSIM_PYTHON3 /usr/bin/python3)
else()
  find_program(FRAGSIM_PYTHON3 NAMES python3 NO_CACHE)
endif()
find_program(FRAGSIM_CHROMIUM NAMES chromium chromium-browser google-chrome PATHS /usr/bin NO_CACHE)
if(FRAGSIM_PYTHON3 AND FRAGSIM_CHROMIUM)
  add_test(NAME Viewer.HeadlessChromium
    COMMAND ${FRAGSIM_PYTHON3} ${CMAKE_SOURCE_DIR}/tests/viewer/check_viewer.py
            --fragsim $<TARGET_FILE:fragsim> --chromium ${FRAGSIM_CHROMIUM}
            --source ${CMAKE_SOURCE_DIR} --work ${CMAKE_BINARY_DIR}/viewer_test)
  set_tests_properties(Viewer.HeadlessChromium PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
else()
  message(STATUS "fragsim: Python 3 or Chromium not found: the headless viewer test is not registered")
endif()
