// SuiteSparse's memory, kept for reuse. UMFPACK allocates its frontal workspace and factors
// anew on every numeric factorization (tens to hundreds of MB on a 2D mesh); glibc serves
// blocks that large by mmap and returns them at free, so each factorization paid for fresh
// zeroed pages: two thirds of a 32 x 32 plate's step were the kernel's page faults and
// glibc's memset. SuiteSparse allocates through the function pointers of SuiteSparse_config;
// these point here, and freed blocks wait in a cache of 256 for a request of their size or
// up to a quarter less. Thread-safe; once the cache holds a factorization's blocks, the
// next factorization allocates nothing from the system.
#pragma once

#include <cstddef>

namespace flexmbd::suitesparse_memory {

// Points SuiteSparse_config's allocator at this cache. Idempotent; makeKktSolver calls it
// before any SuiteSparse call of this program.
void install();

// Frees every cached block (a solver's destructor calls it: memory goes back to the system
// once a simulation is done).
void trim();

// Bytes held in the cache now (for tests).
std::size_t cachedBytes();

}  // namespace flexmbd::suitesparse_memory
