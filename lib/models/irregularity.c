/* Random track irregularity: the spectra of docs/irregularity.md, their
 * exact variance over a wavelength window, and the random-phase harmonic
 * series that samples a profile from them. */
#include "irregularity.h"

#include <math.h>
#include <stdlib.h>

#define VTB_PI 3.14159265358979323846
#define VTB_NSPECTRA 9

/* Samples per block: every block restarts each harmonic's rotation from
 * cos()/sin() of its exact phase, so round-off never builds up over more
 * than this many rotations. */
#define VTB_IRR_BLOCK 256

/* FRA coefficient k of the vertical-profile spectrum. */
#define VTB_FRA_K 0.25

enum shape {
    SHAPE_GERMAN, /* A Wc^2 / ((W^2 + Wr^2)(W^2 + Wc^2)) */
    SHAPE_FRA,    /* k A Wc^2 / (W^2 (W^2 + Wc^2)) */
    SHAPE_SATO    /* A / W^3 */
};

/* A in m^2 rad/m (German, FRA: "m rad"; the FRA tables quote cm^2 rad/m,
 * converted here by 1e-4) or rad^2 (Sato); Wr, Wc in rad/m. */
static const struct {
    enum shape shape;
    double A, Wr, Wc;
} spectra[VTB_NSPECTRA] = {
    [VTB_SPECTRUM_GERMAN_LOW] = {SHAPE_GERMAN, 4.032e-7, 0.0206, 0.8246},
    [VTB_SPECTRUM_GERMAN_HIGH] = {SHAPE_GERMAN, 1.080e-6, 0.0206, 0.8246},
    [VTB_SPECTRUM_FRA_1] = {SHAPE_FRA, 1.2107e-4, 0.0, 0.8245},
    [VTB_SPECTRUM_FRA_2] = {SHAPE_FRA, 1.0181e-4, 0.0, 0.8245},
    [VTB_SPECTRUM_FRA_3] = {SHAPE_FRA, 0.6816e-4, 0.0, 0.8245},
    [VTB_SPECTRUM_FRA_4] = {SHAPE_FRA, 0.5376e-4, 0.0, 0.8245},
    [VTB_SPECTRUM_FRA_5] = {SHAPE_FRA, 0.2095e-4, 0.0, 0.8245},
    [VTB_SPECTRUM_FRA_6] = {SHAPE_FRA, 0.0339e-4, 0.0, 0.8245},
    [VTB_SPECTRUM_SHORT_WAVE] = {SHAPE_SATO, 4.15e-8, 0.0, 0.0},
};

static int known_spectrum(int spectrum) { return spectrum >= 0 && spectrum < VTB_NSPECTRA; }

static double psd(int spectrum, double W)
{
    double A = spectra[spectrum].A, Wr = spectra[spectrum].Wr, Wc = spectra[spectrum].Wc;
    double W2 = W * W;
    switch (spectra[spectrum].shape) {
    case SHAPE_GERMAN: return A * Wc * Wc / ((W2 + Wr * Wr) * (W2 + Wc * Wc));
    case SHAPE_FRA: return VTB_FRA_K * A * Wc * Wc / (W2 * (W2 + Wc * Wc));
    case SHAPE_SATO: return A / (W2 * W);
    }
    return NAN;
}

/* Integral of 1/(W^2 + p^2) over [a, b]: (atan(b/p) - atan(a/p))/p, in the
 * form that does not cancel when a and b are both far above p. */
static double int_lorentz(double p, double a, double b)
{
    return atan(p * (b - a) / (p * p + a * b)) / p;
}

/* h(t1) - h(t2) for h(t) = t - atan(t), t1 >= t2 >= 0.  For small t, h is
 * t^3/3 - t^5/5 + ..., which t - atan(t) would lose to cancellation. */
static double h_series(double t)
{
    double t2 = t * t, term = t * t2, sum = 0.0;
    for (int k = 1; k < 40; ++k) {
        double add = term / (2 * k + 1);
        sum += (k & 1) ? add : -add;
        if (add < 1e-18 * sum) break;
        term *= t2;
    }
    return sum;
}

static double h_diff(double t1, double t2)
{
    if (t1 < 0.1) return h_series(t1) - h_series(t2);
    double d = t1 - t2;
    return d - atan(d / (1.0 + t1 * t2));
}

/* Integral of p^2 / (W^2 (W^2 + p^2)) over [a, b]: with t = p/W it is
 * (h(p/a) - h(p/b)) / p, accurate where 1/W^2 - 1/(W^2 + p^2) would cancel. */
static double int_high(double p, double a, double b) { return h_diff(p / a, p / b) / p; }

/* Integral of the PSD over spatial angular frequencies [a, b], 0 < a < b. */
static double band_variance(int spectrum, double a, double b)
{
    double A = spectra[spectrum].A, Wr = spectra[spectrum].Wr, Wc = spectra[spectrum].Wc;
    switch (spectra[spectrum].shape) {
    case SHAPE_GERMAN: {
        /* A Wc^2/(Wc^2 - Wr^2) * (1/(W^2+Wr^2) - 1/(W^2+Wc^2)); the bracket
         * integrates to T(Wr) - T(Wc) = U(Wc) - U(Wr) with T = int_lorentz,
         * U = int_high.  Take the difference that cancels less: T below
         * the corner frequencies, U above them. */
        double c = A * Wc * Wc / (Wc * Wc - Wr * Wr);
        double tr = int_lorentz(Wr, a, b), tc = int_lorentz(Wc, a, b);
        double ur = int_high(Wr, a, b), uc = int_high(Wc, a, b);
        if ((tr - tc) * (uc + ur) >= (uc - ur) * (tr + tc)) return c * (tr - tc);
        return c * (uc - ur);
    }
    case SHAPE_FRA: return VTB_FRA_K * A * int_high(Wc, a, b);
    case SHAPE_SATO: {
        double ia = 1.0 / a, ib = 1.0 / b;
        return 0.5 * A * ((b - a) * ia * ib) * (ia + ib);
    }
    }
    return NAN;
}

/* Angular frequency window of a wavelength window; VTB_OK or
 * VTB_E_INVALID. */
static int window(double wavelength_min, double wavelength_max, double *Wlo, double *Whi)
{
    if (!(wavelength_min > 0.0) || !(wavelength_max > wavelength_min) ||
        !vtb_finite(wavelength_max))
        return VTB_E_INVALID;
    *Wlo = 2.0 * VTB_PI / wavelength_max;
    *Whi = 2.0 * VTB_PI / wavelength_min;
    if (!vtb_finite(*Whi) || !(*Wlo > 0.0) || !(*Whi > *Wlo)) return VTB_E_INVALID;
    return VTB_OK;
}

int vtb_spectrum_psd(int spectrum, double W, double *S)
{
    if (S == NULL) return VTB_E_NULL;
    if (!known_spectrum(spectrum)) return VTB_E_KEY;
    if (!(W > 0.0) || !vtb_finite(W)) return VTB_E_INVALID;
    double v = psd(spectrum, W);
    if (!vtb_finite(v)) return VTB_E_NUMERIC;
    *S = v;
    return VTB_OK;
}

int vtb_spectrum_variance(int spectrum, double wavelength_min, double wavelength_max,
                          double *variance)
{
    if (variance == NULL) return VTB_E_NULL;
    if (!known_spectrum(spectrum)) return VTB_E_KEY;
    double a, b;
    int st = window(wavelength_min, wavelength_max, &a, &b);
    if (st != VTB_OK) return st;
    double v = band_variance(spectrum, a, b);
    if (!vtb_finite(v) || v < 0.0) return VTB_E_NUMERIC;
    *variance = v;
    return VTB_OK;
}

/* ---- Random numbers: splitmix64 seeds xoshiro256** (Vigna). ---- */

struct rng {
    uint64_t s[4];
};

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

static void rng_seed(struct rng *g, uint64_t seed)
{
    for (int k = 0; k < 4; ++k) g->s[k] = splitmix64(&seed);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

static uint64_t rng_next(struct rng *g)
{
    uint64_t *s = g->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

/* Uniform in [0, 1), 53 random bits. */
static double rng_uniform(struct rng *g) { return (double)(rng_next(g) >> 11) * 0x1.0p-53; }

/* ---- The harmonic series. ---- */

size_t vtb_irr_harmonic_count(double wavelength_min, double wavelength_max)
{
    double octaves = log2(wavelength_max) - log2(wavelength_min);
    double h = ceil(VTB_IRR_PER_OCTAVE * octaves);
    return h > VTB_IRR_MIN_HARMONICS ? (size_t)h : (size_t)VTB_IRR_MIN_HARMONICS;
}

/* Harmonic j: frequency W[j], amplitude amp[j], phase ph[j], and the
 * rotation by W[j] dx, (cw[j], sw[j]). */
struct harmonics {
    size_t count;
    double *W, *amp, *ph, *cw, *sw;
};

static void harmonics_free(struct harmonics *h) { free(h->W); }

/* Checks the arguments and draws the harmonics. */
static int harmonics_make(struct harmonics *h, int spectrum, double wavelength_min,
                          double wavelength_max, double x0, double dx, size_t n, uint64_t seed,
                          const double *r)
{
    h->W = NULL;
    if (r == NULL) return VTB_E_NULL;
    if (!known_spectrum(spectrum)) return VTB_E_KEY;
    double Wlo, Whi;
    int st = window(wavelength_min, wavelength_max, &Wlo, &Whi);
    if (st != VTB_OK) return st;
    /* chainages beyond 1e12 m (and steps beyond 1e9 m) would make the
     * phases W x lose every digit, or overflow into NaN */
    double x_last = x0 + (double)(n - 1) * dx;
    if (n == 0 || !(dx > 0.0) || !(dx <= 1e9) || !(fabs(x0) <= 1e12) || !(fabs(x_last) <= 1e12))
        return VTB_E_INVALID;

    size_t H = vtb_irr_harmonic_count(wavelength_min, wavelength_max);
    double *mem = malloc(5 * H * sizeof *mem);
    if (mem == NULL) return VTB_E_NOMEM;
    h->count = H;
    h->W = mem;
    h->amp = mem + H;
    h->ph = mem + 2 * H;
    h->cw = mem + 3 * H;
    h->sw = mem + 4 * H;

    /* H bins of equal width in log W; the harmonic of bin j sits at a
     * uniformly random W inside it and carries the variance of the bin, so
     * that the variances add up to the integral of S over the window for
     * any draw, and no two windows of the profile repeat. */
    struct rng g;
    rng_seed(&g, seed);
    double lo = log(Wlo), span = log(Whi) - lo;
    double e0 = Wlo;
    for (size_t j = 0; j < H; ++j) {
        double e1 = j + 1 == H ? Whi : exp(lo + span * (double)(j + 1) / (double)H);
        double u = rng_uniform(&g);
        double phase = 2.0 * VTB_PI * rng_uniform(&g);
        double W = e0 + u * (e1 - e0);
        double var = band_variance(spectrum, e0, e1);
        h->W[j] = W;
        h->amp[j] = sqrt(2.0 * (var > 0.0 ? var : 0.0));
        h->ph[j] = phase;
        h->cw[j] = cos(W * dx);
        h->sw[j] = sin(W * dx);
        if (!vtb_finite(h->amp[j])) {
            harmonics_free(h);
            h->W = NULL;
            return VTB_E_NUMERIC;
        }
        e0 = e1;
    }
    return VTB_OK;
}

int vtb_irregularity_generate(int spectrum, double wavelength_min, double wavelength_max,
                              double x0, double dx, size_t n, uint64_t seed, double *r)
{
    struct harmonics h;
    int st = harmonics_make(&h, spectrum, wavelength_min, wavelength_max, x0, dx, n, seed, r);
    if (st != VTB_OK) return st;

    /* Each harmonic a cos(W x + ph) advances from sample to sample by the
     * rotation (cos W dx, sin W dx): 4 multiplications instead of a cos(),
     * restarted from the exact phase at every block. */
    for (size_t i0 = 0; i0 < n; i0 += VTB_IRR_BLOCK) {
        size_t m = n - i0 < VTB_IRR_BLOCK ? n - i0 : VTB_IRR_BLOCK;
        double xb = x0 + (double)i0 * dx;
        double acc[VTB_IRR_BLOCK] = {0.0};
        size_t j = 0;
        /* Four harmonics at a time: four independent rotation chains keep
         * the multipliers busy (one chain is bound by its latency). */
        for (; j + 4 <= h.count; j += 4) {
            double c[4], s[4], a[4], C[4], S[4];
            for (size_t q = 0; q < 4; ++q) {
                double th = h.W[j + q] * xb + h.ph[j + q];
                c[q] = cos(th);
                s[q] = sin(th);
                a[q] = h.amp[j + q];
                C[q] = h.cw[j + q];
                S[q] = h.sw[j + q];
            }
            for (size_t k = 0; k < m; ++k) {
                acc[k] += (a[0] * c[0] + a[1] * c[1]) + (a[2] * c[2] + a[3] * c[3]);
                for (size_t q = 0; q < 4; ++q) {
                    double cn = c[q] * C[q] - s[q] * S[q];
                    s[q] = s[q] * C[q] + c[q] * S[q];
                    c[q] = cn;
                }
            }
        }
        for (; j < h.count; ++j) {
            double th = h.W[j] * xb + h.ph[j];
            double c = cos(th), s = sin(th);
            double a = h.amp[j], C = h.cw[j], S = h.sw[j];
            for (size_t k = 0; k < m; ++k) {
                acc[k] += a * c;
                double cn = c * C - s * S;
                s = s * C + c * S;
                c = cn;
            }
        }
        for (size_t k = 0; k < m; ++k) r[i0 + k] = acc[k];
    }
    harmonics_free(&h);
    return VTB_OK;
}

int vtb_irr_generate_direct(int spectrum, double wavelength_min, double wavelength_max,
                            double x0, double dx, size_t n, uint64_t seed, double *r)
{
    struct harmonics h;
    int st = harmonics_make(&h, spectrum, wavelength_min, wavelength_max, x0, dx, n, seed, r);
    if (st != VTB_OK) return st;
    for (size_t i = 0; i < n; ++i) {
        double x = x0 + (double)i * dx, sum = 0.0;
        for (size_t j = 0; j < h.count; ++j) sum += h.amp[j] * cos(h.W[j] * x + h.ph[j]);
        r[i] = sum;
    }
    harmonics_free(&h);
    return VTB_OK;
}
