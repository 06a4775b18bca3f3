# Writes OUTPUT, a C++ source defining ffr::viewer_page(): the episode viewer's page
# (src/render/viewer/viewer.html) with its style sheet and script put in place, so that
# `ffr view` writes one self-contained file and the binary needs no files beside it.
# Run as `cmake -DSOURCE_DIR=... -DOUTPUT=... -P EmbedViewer.cmake`.
file(READ "${SOURCE_DIR}/viewer.html" page)
file(READ "${SOURCE_DIR}/viewer.css" style)
file(READ "${SOURCE_DIR}/viewer.js" script)
string(REPLACE "/*@STYLE@*/" "${style}" page "${page}")
string(REPLACE "/*@SCRIPT@*/" "${script}" page "${page}")
string(FIND "${page}" ")ffr_viewer\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "the viewer's sources contain the raw-string delimiter )ffr_viewer\"")
endif()
# GCC takes string literals of any length, but split at the data marker so that the
# writer can put the data in between without searching the page.
set(marker "/*@DATA@*/")
string(LENGTH "${marker}" marker_length)
string(FIND "${page}" "${marker}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "viewer.html has no /*@DATA@*/ marker")
endif()
string(SUBSTRING "${page}" 0 ${at} before)
math(EXPR after_start "${at} + ${marker_length}")
string(SUBSTRING "${page}" ${after_start} -1 after)
file(WRITE "${OUTPUT}.tmp" "// Generated from src/render/viewer/ by cmake/EmbedViewer.cmake; do not edit.\n"
  "#include \"render/viewer_page.hpp\"\n\n"
  "namespace ffr {\n\n"
  "ViewerPage viewer_page() {\n"
  "  return {R\"ffr_viewer(${before})ffr_viewer\",\n"
  "          R\"ffr_viewer(${after})ffr_viewer\"};\n"
  "}\n\n"
  "}  // namespace ffr\n")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
