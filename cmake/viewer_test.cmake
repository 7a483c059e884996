# The run viewer (viewer.html) in headless Chromium: tests/viewer/check_viewer.py runs a
# small collision with snapshots, opens its viewer.html and checks that it loads without
# a console error, that two slider positions draw different pictures and that the page
# stays within its size budget (docs/VIEWER.md). Skipped (not failed) when Python 3 or
# Chromium is missing; scripts/setup.sh installs both. The report's width check
# (Report.FitsTheWindowInHeadlessChromium) is registered beside it, on the same conditions.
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
  # The study report fits a 1280 and a 1920 px window: no sideways scrolling, no table cut off
  # (tests/report/check_report_width.py, on a small study with variants and a refinement).
  add_test(NAME Report.FitsTheWindowInHeadlessChromium
    COMMAND ${FRAGSIM_PYTHON3} ${CMAKE_SOURCE_DIR}/tests/report/check_report_width.py
            --fragsim $<TARGET_FILE:fragsim> --chromium ${FRAGSIM_CHROMIUM} --work ${CMAKE_BINARY_DIR}/report_width_test)
  set_tests_properties(Report.FitsTheWindowInHeadlessChromium PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77)
else()
  message(STATUS "fragsim: Python 3 or Chromium not found: the headless viewer and report tests are not registered")
endif()
