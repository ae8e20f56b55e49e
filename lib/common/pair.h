/* Two doubles operated on at once, where the compiler has vector types
 * (GCC, Clang): elementwise +, -, * on a pair round exactly as the same
 * scalar operations, so a sweep written over pairs gives the scalar loop's
 * results bit for bit; only sums across a sweep (reductions) reorder. */
#ifndef VTB_PAIR_H
#define VTB_PAIR_H

#include <string.h>

#if defined(__GNUC__)
#define VTB_HAVE_PAIR 1
typedef double vtb_pair __attribute__((vector_size(16), aligned(8)));

static inline vtb_pair vtb_pair_load(const double *p)
{
    vtb_pair v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline void vtb_pair_store(double *p, vtb_pair v) { memcpy(p, &v, sizeof v); }
#else
#define VTB_HAVE_PAIR 0
#endif

#endif
