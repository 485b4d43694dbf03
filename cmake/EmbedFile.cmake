# Script mode: writes OUT, a C++ source defining SYMBOL as the text of IN.
# With DROP_TOP and DROP_ITEM (lists; ITEMS the array they apply to), those members are
# left out first: the documentation a table carries for its readers (sources, notes),
# which no code reads and every process would otherwise parse at start-up.
file(READ "${IN}" content)
string(REPLACE "," ";" DROP_TOP "${DROP_TOP}")
string(REPLACE "," ";" DROP_ITEM "${DROP_ITEM}")
if(DROP_TOP)
  foreach(key IN LISTS DROP_TOP)
    string(JSON content ERROR_VARIABLE missing REMOVE "${content}" ${key})
  endforeach()
endif()
if(DROP_ITEM)
  string(JSON count LENGTH "${content}" ${ITEMS})
  math(EXPR last "${count} - 1")
  foreach(i RANGE ${last})
    foreach(key IN LISTS DROP_ITEM)
      string(JSON content ERROR_VARIABLE missing REMOVE "${content}" ${ITEMS} ${i} ${key})
    endforeach()
  endforeach()
endif()
set(delim "holistic_embed")  # C++ allows at most 16 characters
file(WRITE "${OUT}" "// Generated from ${IN}; do not edit.\nnamespace holistic::embedded {\nextern const char* const ${SYMBOL};\nconst char* const ${SYMBOL} = R\"${delim}(${content})${delim}\";\n}\n")
