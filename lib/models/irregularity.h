/* Random track irregularity: private interface for the tests.
 * The method is written out in docs/irregularity.md. */
#ifndef VTB_IRREGULARITY_H
#define VTB_IRREGULARITY_H

#include <stddef.h>
#include <stdint.h>

#include "internal.h"

/* Harmonics per octave of the wavelength window, and the least number of
 * harmonics of any window. */
#define VTB_IRR_PER_OCTAVE 128
#define VTB_IRR_MIN_HARMONICS 64

/* Number of harmonics vtb_irregularity_generate() uses for the wavelength
 * window [wavelength_min, wavelength_max] (both checked by the caller). */
VTB_HIDDEN size_t vtb_irr_harmonic_count(double wavelength_min, double wavelength_max);

/* The same profile as vtb_irregularity_generate(), with the same arguments
 * and checks, evaluated directly (one cos() per harmonic and sample) instead
 * of by the rotation recurrence: the reference the tests compare with. */
VTB_HIDDEN int vtb_irr_generate_direct(int spectrum, double wavelength_min,
                                       double wavelength_max, double x0, double dx, size_t n,
                                       uint64_t seed, double *r);

#endif
