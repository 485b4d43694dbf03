# Script mode: writes OUT, a C++ source defining SYMBOL as the text of IN.
file(READ "${IN}" content)
set(delim "holistic_embed")  # C++ allows at most 16 characters
file(WRITE "${OUT}" "// Generated from ${IN}; do not edit.\nnamespace holistic::embedded {\nextern const char* const ${SYMBOL};\nconst char* const ${SYMBOL} = R\"${delim}(${content})${delim}\";\n}\n")
