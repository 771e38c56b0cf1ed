#pragma once
// GEOREG_MULTIVERSION: GCC builds the marked function for AVX-512 (x86-64-v4), AVX2 (x86-64-v3)
// and baseline x86-64, and picks one when the program loads (ifunc), so a portable binary runs
// the hot kernels (descriptor matching, FPFH pair features) at the machine's vector width. The
// kernels are plain loops or GCC vector extensions, no intrinsics. The project compiles with
// -std=c++17, not gnu++17, which keeps -ffp-contract=off: no clone fuses a multiply-add, so all
// clones give bit-identical results. Elsewhere (other compilers or CPUs) it expands to nothing.

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define GEOREG_MULTIVERSION __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define GEOREG_MULTIVERSION
#endif
