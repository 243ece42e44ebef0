// Debian's ITK 5.2 generated itk_compiler_detection.h for GCC alone and stops any other
// compiler with "Unsupported compiler". The fuzz build (clang, for libFuzzer) includes this
// header first in every translation unit that sees ITK (-include): ITK's detection header is
// read once here, with clang shown as the system's GCC 12, and its include guard keeps it so.
// ITK uses nothing that differs between the two compilers.
#pragma once
#pragma push_macro("__clang__")
#pragma push_macro("__GNUC__")
#pragma push_macro("__GNUC_MINOR__")
#undef __clang__
#undef __GNUC__
#undef __GNUC_MINOR__
#define __GNUC__ 12
#define __GNUC_MINOR__ 2
#include <itk_compiler_detection.h>
#pragma pop_macro("__GNUC_MINOR__")
#pragma pop_macro("__GNUC__")
#pragma pop_macro("__clang__")
