#pragma once
// Hot loops that vectorise are compiled three times, for AVX-512, for AVX2 and for the x86-64
// baseline (SSE2), and the CPU picks one at load time: a portable binary, and four or eight times
// the lanes where the CPU has them. With -ffp-contract=off (CMakeLists.txt) every operation stays
// an IEEE add or multiply, so a clone differs from another only in the order of its lane sums.
// Off when the whole build already targets the CPU (LMM_NATIVE), and on compilers without
// target_clones.

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__AVX2__)
#define LMM_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define LMM_VECTOR_CLONES
#endif
