// The default tonal art map as drawn at build time by nprt_make_tam (shading/tools/make_tam.cpp),
// embedded as the symbols tonal_art_map.cpp looks for (weakly: a program without this object
// draws the map instead).
#ifndef NPRT_TAM_BLOB
#error "NPRT_TAM_BLOB names the map's file"
#endif
asm(".section .rodata\n"
    ".balign 16\n"
    ".global nprt_builtin_tam\n"
    "nprt_builtin_tam:\n"
    ".incbin \"" NPRT_TAM_BLOB "\"\n"
    ".global nprt_builtin_tam_end\n"
    "nprt_builtin_tam_end:\n"
    ".previous\n");
