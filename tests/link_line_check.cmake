# ctest -P script: a test target's link line (CMake's link.txt) must name REQUIRED and
# none of the libraries matching FORBIDDEN.
#   cmake -DLINK_TXT=<dir>/link.txt -DREQUIRED=<regex> -DFORBIDDEN=<regex> -P link_line_check.cmake
if(NOT EXISTS "${LINK_TXT}")
  message(FATAL_ERROR "no link line at '${LINK_TXT}' (is the target built?)")
endif()
file(READ "${LINK_TXT}" line)
if(NOT line MATCHES "${REQUIRED}")
  message(FATAL_ERROR "the link line does not name ${REQUIRED}: ${line}")
endif()
string(REGEX MATCHALL "[^ ]*(${FORBIDDEN})[^ ]*" bad "${line}")
if(bad)
  message(FATAL_ERROR "the link line names ${bad}: ${line}")
endif()
