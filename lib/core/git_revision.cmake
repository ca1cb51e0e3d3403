# cmake -P script, run at every build: writes OUTPUT, the definition of hvio::gitRevision()
# (core/version.h), from `git describe` of SOURCE_DIR ("unknown" outside a git checkout; "+"
# appended when tracked files differ from HEAD). The file is rewritten only when that changes, so
# an unchanged checkout recompiles nothing.
execute_process(
  COMMAND git -C "${SOURCE_DIR}" describe --always --dirty=+ --abbrev=12
  OUTPUT_VARIABLE revision OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE rc ERROR_QUIET)
if(NOT rc EQUAL 0 OR revision STREQUAL "")
  set(revision "unknown")
endif()
set(content "// Written by lib/core/git_revision.cmake at build time.\n#include \"core/version.h\"\n\nnamespace hvio {\n\nconst char* gitRevision() { return \"${revision}\"; }\n\n}  // namespace hvio\n")
file(WRITE "${OUTPUT}.new" "${content}")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different "${OUTPUT}.new" "${OUTPUT}")
file(REMOVE "${OUTPUT}.new")
