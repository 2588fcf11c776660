# cmake -DINPUT=file -DOUTPUT=file.cc -DSYMBOL=name -P legd_embed_file.cmake
# Writes a C++ source defining `const unsigned char SYMBOL[]` and
# `const size_t SYMBOL_size` in namespace legd::embedded with INPUT's bytes.
file(READ ${INPUT} hex HEX)
string(LENGTH "${hex}" len)
math(EXPR size "${len} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
string(REGEX REPLACE "(0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,0x..,)" "\\1\n" bytes "${bytes}")
file(WRITE ${OUTPUT}.tmp "// Generated from ${INPUT} by cmake/legd_embed_file.cmake. Do not edit.\n#include <cstddef>\nnamespace legd::embedded {\nextern const unsigned char ${SYMBOL}[];\nextern const size_t ${SYMBOL}_size;\nconst unsigned char ${SYMBOL}[] = {\n${bytes}\n};\nconst size_t ${SYMBOL}_size = ${size};\n}  // namespace legd::embedded\n")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
