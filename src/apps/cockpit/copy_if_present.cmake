# Copies SRC to DST when SRC exists (three.js, from npm at build time); says so when it does not.
if(EXISTS "${SRC}")
  file(COPY_FILE "${SRC}" "${DST}" ONLY_IF_DIFFERENT)
else()
  message(STATUS "three.js not installed (scripts/install-web-deps.sh): the cockpit's page will draw its 2-D view only")
endif()
