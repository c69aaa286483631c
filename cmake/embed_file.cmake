# Writes OUTPUT: a C++ file defining SYMBOL as the text of INPUT, split into chunks that every
# compiler accepts as raw string literals.
file(READ ${INPUT} content HEX)
string(LENGTH "${content}" hex_length)
set(body "")
set(offset 0)
while(offset LESS hex_length)
  string(SUBSTRING "${content}" ${offset} 2048 chunk)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," chunk "${chunk}")
  string(APPEND body "${chunk}\n")
  math(EXPR offset "${offset} + 2048")
endwhile()
file(WRITE ${OUTPUT} "// Generated from ${INPUT}; do not edit.\n#include <cstddef>\nnamespace mloco::embedded {\nextern const char ${SYMBOL}[];\nextern const std::size_t ${SYMBOL}_size;\nconst char ${SYMBOL}[] = {\n${body}'\\0'};\nconst std::size_t ${SYMBOL}_size = sizeof(${SYMBOL}) - 1;\n}\n")
