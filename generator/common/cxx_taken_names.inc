// Names that are not C++ keywords but that the generated code, its includes or the compiler
// already use, one string literal a line; generator/common/cxx_name.hpp and the renderer's name
// check (generator/render/stvkc_render/model_file.py) both read this file, as cxx_keywords.inc.
// A model named after one compiles to a namespace or a file that breaks far from the cause:
// `stvk::models::std` hides ::std in the generated code, `errno` and `assert` are macros that
// expand inside `namespace errno {`, and GNU mode (-std=gnu++20, CMake's default) predefines
// `linux` and `unix` as 1. Keep one quoted word per line: the Python side reads nothing else.

// namespaces the generated code and the runtime name
"std",
"stvk",
"models",
"detail",
"Eigen",

// macros of the C and C++ standard library headers the generated code and apps include
"assert",
"errno",
"NULL",
"EOF",
"BUFSIZ",
"FILENAME_MAX",
"stdin",
"stdout",
"stderr",
"offsetof",
"setjmp",
"va_arg",
"va_copy",
"va_end",
"va_start",
"CHAR_BIT",
"INT_MAX",
"INT_MIN",
"SIZE_MAX",
"RAND_MAX",
"EXIT_SUCCESS",
"EXIT_FAILURE",
"HUGE_VAL",
"INFINITY",
"NAN",
"EDOM",
"ERANGE",
"EILSEQ",
"NDEBUG",
"M_PI",

// macros compilers and system headers predefine (GNU mode, glibc's <sys/sysmacros.h>)
"linux",
"unix",
"i386",
"major",
"minor",
"makedev",
