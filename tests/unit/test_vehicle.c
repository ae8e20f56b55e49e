/*
 * test_vehicle: the 21-DOF vehicle matrices (docs/MODEL.md section 2).
 *
 * M diagonal with the right masses; K and C exactly symmetric; K positive
 * semi-definite with exactly nine zero-energy modes, which are the nine
 * rigid-body motions derived here from the geometry; the static wheel
 * loads from an independent solve, and through the public integrator on a
 * rigid track.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dense_solve.h"
#include "vtb_check.h"
#include "vtbrake.h"

#define ND VTB_NUM_DOF
#define G_ACC 9.81

/* DOF numbering of vtbrake.h */
enum { ZC = 0, THC = 1, XC = 2 };
static int ZT(int j) { return 3 + 3 * j; }
static int THT(int j) { return 4 + 3 * j; }
static int XT(int j) { return 5 + 3 * j; }
static int ZW(int k) { return 9 + 3 * k; }
static int PHI(int k) { return 10 + 3 * k; }
static int XW(int k) { return 11 + 3 * k; }

/* Cyclic Jacobi eigenvalue routine for a symmetric n x n matrix (row-major,
 * destroyed).  Eigenvalues into w, eigenvectors into the columns of V. */
static void jacobi_eigen(int n, double *A, double *w, double *V)
{
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) V[i * n + j] = i == j ? 1.0 : 0.0;
    double frob = 0.0;
    for (int i = 0; i < n * n; ++i) frob += A[i] * A[i];
    for (int sweep = 0; sweep < 100; ++sweep) {
        double off = 0.0;
        for (int p = 0; p < n; ++p)
            for (int q = p + 1; q < n; ++q) off += 2.0 * A[p * n + q] * A[p * n + q];
        if (off <= 1e-32 * frob) break;
        for (int p = 0; p < n; ++p)
            for (int q = p + 1; q < n; ++q) {
                double apq = A[p * n + q];
                if (apq == 0.0) continue;
                double theta = (A[q * n + q] - A[p * n + p]) / (2.0 * apq);
                double t = (theta >= 0.0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < n; ++k) { /* A <- A J (columns p, q) */
                    double akp = A[k * n + p], akq = A[k * n + q];
                    A[k * n + p] = c * akp - s * akq;
                    A[k * n + q] = s * akp + c * akq;
                }
                for (int k = 0; k < n; ++k) { /* A <- J' A (rows p, q) */
                    double apk = A[p * n + k], aqk = A[q * n + k];
                    A[p * n + k] = c * apk - s * aqk;
                    A[q * n + k] = s * apk + c * aqk;
                }
                for (int k = 0; k < n; ++k) {
                    double vkp = V[k * n + p], vkq = V[k * n + q];
                    V[k * n + p] = c * vkp - s * vkq;
                    V[k * n + q] = s * vkp + c * vkq;
                }
            }
    }
    for (int i = 0; i < n; ++i) w[i] = A[i * n + i];
}

static void matvec(const double *A, const double *x, double *y)
{
    for (int i = 0; i < ND; ++i) {
        double s = 0.0;
        for (int j = 0; j < ND; ++j) s += A[i * ND + j] * x[j];
        y[i] = s;
    }
}

static double maxabs(const double *a, int n)
{
    double m = 0.0;
    for (int i = 0; i < n; ++i) m = fmax(m, fabs(a[i]));
    return m;
}

static double par(const vtb_vehicle *v, int key)
{
    double x = NAN;
    vtb_vehicle_get(v, key, &x);
    return x;
}

static void sort_ascending(int n, double *w, int *order)
{
    for (int i = 0; i < n; ++i) order[i] = i;
    for (int a = 1; a < n; ++a)
        for (int b = a; b > 0 && w[order[b - 1]] > w[order[b]]; --b) {
            int t = order[b];
            order[b] = order[b - 1];
            order[b - 1] = t;
        }
}

int main(void)
{
    vtb_vehicle *veh = NULL;
    if (vtb_vehicle_create(&veh) != VTB_OK) return 1;
    const double mc = par(veh, VTB_VEHICLE_MC), Jc = par(veh, VTB_VEHICLE_JC);
    const double mt = par(veh, VTB_VEHICLE_MT), Jt = par(veh, VTB_VEHICLE_JT);
    const double mw = par(veh, VTB_VEHICLE_MW), Jw = par(veh, VTB_VEHICLE_JW);
    const double ksz = par(veh, VTB_VEHICLE_KSZ), ksx = par(veh, VTB_VEHICLE_KSX);
    const double kpz = par(veh, VTB_VEHICLE_KPZ), kpx = par(veh, VTB_VEHICLE_KPX);
    const double lc = par(veh, VTB_VEHICLE_LC), lt = par(veh, VTB_VEHICLE_LT);
    const double h1 = par(veh, VTB_VEHICLE_H1), h2 = par(veh, VTB_VEHICLE_H2),
                 h3 = par(veh, VTB_VEHICLE_H3);

    static double M[ND * ND], C[ND * ND], K[ND * ND];
    CHECK_INT("vtb_vehicle_matrices status", vtb_vehicle_matrices(veh, M, C, K), VTB_OK);

    /* ---- M: diagonal with the body masses and inertias ---------------- */
    double mdiag[ND] = {mc, Jc, mc};
    for (int j = 0; j < 2; ++j) mdiag[ZT(j)] = mt, mdiag[THT(j)] = Jt, mdiag[XT(j)] = mt;
    for (int k = 0; k < 4; ++k) mdiag[ZW(k)] = mw, mdiag[PHI(k)] = Jw, mdiag[XW(k)] = mw;
    int offdiag = 0, diag_ok = 1;
    for (int i = 0; i < ND; ++i)
        for (int j = 0; j < ND; ++j) {
            if (i != j && M[i * ND + j] != 0.0) ++offdiag;
            if (i == j && !(M[i * ND + i] == mdiag[i] && mdiag[i] > 0.0)) diag_ok = 0;
        }
    CHECK_INT("M: off-diagonal non-zeros", offdiag, 0);
    CHECK_TRUE("M: diagonal = (mc, Jc, mc, mt, Jt, mt, ..., mw, Jw, mw), all > 0", diag_ok);
    double mz = 0.0, mx = 0.0;
    for (int i = 0; i < ND; i += 3) mz += M[i * ND + i];
    for (int i = 2; i < ND; i += 3) mx += M[i * ND + i];
    double mass = 0.0;
    CHECK_INT("vtb_vehicle_total_mass status", vtb_vehicle_total_mass(veh, &mass), VTB_OK);
    CHECK_NEAR("total mass = mc + 2 mt + 4 mw", mass, mc + 2.0 * mt + 4.0 * mw, 1e-15);
    CHECK_NEAR("total mass, kg (MODEL.md: 24 632)", mass, 24632.0, 1e-12);
    CHECK_NEAR("sum of M over the z DOFs = total mass", mz, mass, 1e-15);
    CHECK_NEAR("sum of M over the x DOFs = total mass", mx, mass, 1e-15);

    /* ---- symmetry ------------------------------------------------------ */
    int asymK = 0, asymC = 0;
    for (int i = 0; i < ND; ++i)
        for (int j = 0; j < ND; ++j) {
            asymK += K[i * ND + j] != K[j * ND + i];
            asymC += C[i * ND + j] != C[j * ND + i];
        }
    CHECK_INT("K exactly symmetric: entries with K(i,j) != K(j,i)", asymK, 0);
    CHECK_INT("C exactly symmetric: entries with C(i,j) != C(j,i)", asymC, 0);

    /* ---- entries that follow directly from the element table ----------- */
    CHECK_NEAR("K(zc,zc) = 2 ksz", K[ZC * ND + ZC], 2.0 * ksz, 1e-14);
    CHECK_NEAR("K(thc,thc) = 2 ksz lc^2 + 2 ksx h1^2", K[THC * ND + THC],
               2.0 * ksz * lc * lc + 2.0 * ksx * h1 * h1, 1e-14);
    CHECK_NEAR("K(xc,xc) = 2 ksx", K[XC * ND + XC], 2.0 * ksx, 1e-14);
    CHECK_NEAR("K(xc,thc) = 2 ksx h1 (spring h1 below the car body CoM)", K[XC * ND + THC],
               2.0 * ksx * h1, 1e-14);
    CHECK_ABS("K(zc,thc) = 0 (bogies symmetric about the CoM)", K[ZC * ND + THC], 0.0,
              1e-12 * ksz * lc);
    CHECK_NEAR("K(thc,zt1) = -ksz lc", K[THC * ND + ZT(0)], -ksz * lc, 1e-14);
    CHECK_NEAR("K(thc,zt2) = +ksz lc", K[THC * ND + ZT(1)], ksz * lc, 1e-14);
    for (int j = 0; j < 2; ++j) {
        char name[96];
        snprintf(name, sizeof name, "K(zt%d,zt%d) = ksz + 2 kpz", j + 1, j + 1);
        CHECK_NEAR(name, K[ZT(j) * ND + ZT(j)], ksz + 2.0 * kpz, 1e-14);
        snprintf(name, sizeof name, "K(tht%d,tht%d) = ksx h2^2 + 2 kpz lt^2 + 2 kpx h3^2", j + 1,
                 j + 1);
        CHECK_NEAR(name, K[THT(j) * ND + THT(j)],
                   ksx * h2 * h2 + 2.0 * kpz * lt * lt + 2.0 * kpx * h3 * h3, 1e-14);
        snprintf(name, sizeof name, "K(xt%d,xt%d) = ksx + 2 kpx", j + 1, j + 1);
        CHECK_NEAR(name, K[XT(j) * ND + XT(j)], ksx + 2.0 * kpx, 1e-14);
    }
    double spin_row = 0.0;
    for (int k = 0; k < 4; ++k) {
        CHECK_NEAR_Q("K(zw,zw) = kpz", K[ZW(k) * ND + ZW(k)], kpz, 1e-14);
        CHECK_NEAR_Q("K(xw,xw) = kpx", K[XW(k) * ND + XW(k)], kpx, 1e-14);
        for (int j = 0; j < ND; ++j)
            spin_row = fmax(spin_row, fabs(K[PHI(k) * ND + j]) + fabs(C[PHI(k) * ND + j]));
    }
    CHECK_ABS("K and C rows of the wheel spins are zero", spin_row, 0.0, 0.0);

    /* ---- the nine rigid-body modes ------------------------------------- */
    /* Heights below the car body CoM (MODEL.md): secondary long. spring at
     * -h1, bogie CoM at -(h1+h2), wheel centre at -(h1+h2+h3).  A point at
     * offset a and height h moves by dz = z + a th, dx = x - h th. */
    const double a_bogie[2] = {lc, -lc};
    double a_wheel[4];
    for (int k = 0; k < 4; ++k) a_wheel[k] = a_bogie[k / 2] + ((k % 2 == 0) ? lt : -lt);
    static double V[9][ND];
    const char *mode_name[9] = {"vertical translation", "longitudinal translation",
                                "spin of wheel 1",      "spin of wheel 2",
                                "spin of wheel 3",      "spin of wheel 4",
                                "rigid pitch",          "bogie 1 + wheels about its sec. x spring",
                                "bogie 2 + wheels about its sec. x spring"};
    memset(V, 0, sizeof V);
    for (int i = 0; i < ND; i += 3) V[0][i] = 1.0;
    for (int i = 2; i < ND; i += 3) V[1][i] = 1.0;
    for (int k = 0; k < 4; ++k) V[2 + k][PHI(k)] = 1.0;
    /* rigid pitch th = 1: pitch of every body 1, z = a, x = -h */
    V[6][THC] = 1.0;
    for (int j = 0; j < 2; ++j) {
        V[6][ZT(j)] = a_bogie[j];
        V[6][THT(j)] = 1.0;
        V[6][XT(j)] = h1 + h2;
    }
    for (int k = 0; k < 4; ++k) {
        V[6][ZW(k)] = a_wheel[k];
        V[6][PHI(k)] = -1.0; /* a wheel turning nose-up rolls backward */
        V[6][XW(k)] = h1 + h2 + h3;
    }
    /* bogie j rotates by 1 about the point h2 above its CoM: the CoM (h2
     * below the pivot) moves +h2 in x, its wheels (h2+h3 below) +(h2+h3) in
     * x and +-lt in z */
    for (int j = 0; j < 2; ++j) {
        double *v = V[7 + j];
        v[THT(j)] = 1.0;
        v[XT(j)] = h2;
        for (int k = 2 * j; k < 2 * j + 2; ++k) {
            v[ZW(k)] = (k % 2 == 0) ? lt : -lt;
            v[PHI(k)] = -1.0;
            v[XW(k)] = h2 + h3;
        }
    }
    const double Kmax = maxabs(K, ND * ND), Cmax = maxabs(C, ND * ND);
    for (int m = 0; m < 9; ++m) {
        double Kv[ND], Cv[ND];
        matvec(K, V[m], Kv);
        matvec(C, V[m], Cv);
        char name[128];
        snprintf(name, sizeof name, "K v = 0 for %s: max|K v| / (max|K| max|v|)",
                 mode_name[m]);
        CHECK_ABS(name, maxabs(Kv, ND) / (Kmax * maxabs(V[m], ND)), 0.0, 1e-14);
        snprintf(name, sizeof name, "C v = 0 for %s", mode_name[m]);
        CHECK_ABS_Q(name, maxabs(Cv, ND) / (Cmax * maxabs(V[m], ND)), 0.0, 1e-14);
    }
    /* a motion that is not rigid must strain something: pitch of the car
     * body alone */
    {
        double u[ND] = {0}, Ku[ND];
        u[THC] = 1.0;
        matvec(K, u, Ku);
        CHECK_TRUE("car body pitch alone is not a zero-energy mode",
                   maxabs(Ku, ND) > 1e-3 * Kmax);
    }

    /* eigenvalues of K: PSD with exactly nine zeros */
    static double A[ND * ND], W[ND], E[ND * ND];
    memcpy(A, K, sizeof A);
    jacobi_eigen(ND, A, W, E);
    int order[ND];
    sort_ascending(ND, W, order);
    double wmax = W[order[ND - 1]];
    int nzero = 0, nneg = 0;
    for (int i = 0; i < ND; ++i) {
        if (fabs(W[i]) < 1e-9 * wmax) ++nzero;
        else if (W[i] < 0.0) ++nneg;
    }
    printf("K eigenvalues (ascending):");
    for (int i = 0; i < ND; ++i) printf(" %.4g", W[order[i]]);
    printf("\n");
    printf("largest zero eigenvalue / max = %.3g, smallest non-zero / max = %.3g\n",
           fabs(W[order[8]]) / wmax, W[order[9]] / wmax);
    CHECK_INT("K: eigenvalues with |lambda| < 1e-9 max", nzero, 9);
    CHECK_INT("K: negative eigenvalues beyond round-off", nneg, 0);
    CHECK_TRUE("K: the 10th eigenvalue is clearly non-zero (> 1e-6 max)",
               W[order[9]] > 1e-6 * wmax);
    {
        static double Ac[ND * ND], Wc[ND], Ec[ND * ND];
        memcpy(Ac, C, sizeof Ac);
        jacobi_eigen(ND, Ac, Wc, Ec);
        double cmax = 0.0;
        for (int i = 0; i < ND; ++i) cmax = fmax(cmax, Wc[i]);
        int cz = 0, cn = 0;
        for (int i = 0; i < ND; ++i) {
            if (fabs(Wc[i]) < 1e-9 * cmax) ++cz;
            else if (Wc[i] < 0.0) ++cn;
        }
        CHECK_INT("C: zero eigenvalues (same nine modes)", cz, 9);
        CHECK_INT("C: negative eigenvalues", cn, 0);
    }

    /* the nine vectors are independent: Gram matrix well conditioned */
    {
        double Gm[81], Gw[9], Ge[81];
        double vn[9];
        for (int a = 0; a < 9; ++a) {
            double s = 0.0;
            for (int i = 0; i < ND; ++i) s += V[a][i] * V[a][i];
            vn[a] = sqrt(s);
        }
        for (int a = 0; a < 9; ++a)
            for (int b = 0; b < 9; ++b) {
                double s = 0.0;
                for (int i = 0; i < ND; ++i) s += V[a][i] * V[b][i];
                Gm[a * 9 + b] = s / (vn[a] * vn[b]);
            }
        jacobi_eigen(9, Gm, Gw, Ge);
        double gmin = Gw[0], gmax = Gw[0];
        for (int a = 1; a < 9; ++a) gmin = fmin(gmin, Gw[a]), gmax = fmax(gmax, Gw[a]);
        printf("Gram matrix of the normalised modes: eigenvalues in [%.4g, %.4g]\n", gmin,
               gmax);
        CHECK_TRUE("the nine modes are linearly independent (min Gram eigenvalue > 1e-3)",
                   gmin > 1e-3);

        /* they span the null space: every null eigenvector of K lies in
         * their span (least squares residual ~ 0) */
        double worst = 0.0;
        for (int z = 0; z < 9; ++z) {
            int col = order[z];
            double e[ND], rhs[9], G2[81];
            for (int i = 0; i < ND; ++i) e[i] = E[i * ND + col];
            for (int a = 0; a < 9; ++a) {
                double s = 0.0;
                for (int i = 0; i < ND; ++i) s += V[a][i] * e[i];
                rhs[a] = s;
                for (int b = 0; b < 9; ++b) {
                    double t = 0.0;
                    for (int i = 0; i < ND; ++i) t += V[a][i] * V[b][i];
                    G2[a * 9 + b] = t;
                }
            }
            if (vtbt_dense_solve(9, G2, rhs) != 0) worst = INFINITY;
            double res = 0.0;
            for (int i = 0; i < ND; ++i) {
                double s = e[i];
                for (int a = 0; a < 9; ++a) s -= rhs[a] * V[a][i];
                res += s * s;
            }
            worst = fmax(worst, sqrt(res));
        }
        CHECK_ABS("null eigenvectors of K lie in the span of the nine modes (max residual)",
                  worst, 0.0, 1e-7);
    }

    /* ---- static wheel loads, solved independently ---------------------- */
    /* Wheels' z fixed at 0, car body x fixed, spins dropped: K_sub q = f. */
    int idx[ND], nu = 0;
    for (int i = 0; i < ND; ++i) {
        int fixed = i == XC;
        for (int k = 0; k < 4; ++k) fixed |= i == ZW(k) || i == PHI(k);
        if (!fixed) idx[nu++] = i;
    }
    CHECK_INT("static problem: unknowns", nu, 12);
    double Ks[ND * ND], f[ND];
    for (int a = 0; a < nu; ++a) {
        for (int b = 0; b < nu; ++b) Ks[a * nu + b] = K[idx[a] * ND + idx[b]];
        int i = idx[a];
        f[a] = (i == ZC || i == ZT(0) || i == ZT(1)) ? -M[i * ND + i] * G_ACC : 0.0;
    }
    CHECK_INT("static problem: K_sub is regular", vtbt_dense_solve(nu, Ks, f), 0);
    double q[ND] = {0}, Kq[ND];
    for (int a = 0; a < nu; ++a) q[idx[a]] = f[a];
    matvec(K, q, Kq);
    const double P_expect = (mc / 2.0 + mt) / 2.0 * G_ACC + mw * G_ACC;
    double P_sum = 0.0, P_static[4];
    for (int k = 0; k < 4; ++k) {
        P_static[k] = Kq[ZW(k)] + mw * G_ACC;
        P_sum += P_static[k];
        char name[96];
        snprintf(name, sizeof name, "static load wheel %d = (mc/2+mt)/2 g + mw g, N", k + 1);
        CHECK_NEAR(name, P_static[k], P_expect, 1e-9);
    }
    CHECK_NEAR("sum of static wheel loads = M g, N", P_sum, mass * G_ACC, 1e-9);
    /* equilibrium of the free DOFs: residual of K q - f_gravity */
    {
        double r = 0.0;
        for (int a = 0; a < nu; ++a) {
            int i = idx[a];
            double fg = (i == ZC || i == ZT(0) || i == ZT(1)) ? -M[i * ND + i] * G_ACC : 0.0;
            r = fmax(r, fabs(-Kq[i] + fg));
        }
        CHECK_ABS("static equilibrium residual of the free DOFs, N", r, 0.0, 1e-6);
    }
    /* deflections, by hand: secondary spring carries mc/2 g, primary
     * (mc/2 + mt)/2 g */
    CHECK_NEAR("static z_c = -(mc g/2)/ksz - ((mc/2+mt) g/2)/kpz", q[ZC],
               -(mc * G_ACC / 2.0) / ksz - ((mc / 2.0 + mt) * G_ACC / 2.0) / kpz, 1e-9);

    /* ---- the same through the public integrator on a rigid track ------- */
    {
        vtb_track *tr = NULL;
        vtb_contact *ct = NULL;
        vtb_integrator *it = NULL;
        int st = vtb_track_create(VTB_TRACK_RIGID, &tr);
        if (st == VTB_OK) st = vtb_contact_create(&ct);
        if (st == VTB_OK) st = vtb_integrator_create(veh, tr, ct, &it);
        CHECK_INT("rigid track: integrator created", st, VTB_OK);
        st = vtb_integrator_init(it);
        printf("vtb_integrator_init: %d \"%s\"\n", st, vtb_integrator_errmsg(it));
        CHECK_INT("rigid track: vtb_integrator_init", st, VTB_OK);
        const double quarter = mass * G_ACC / 4.0;
        printf("M g / 4 = %.6g N (MODEL.md: 60.4 kN)\n", quarter);
        CHECK_NEAR("M g / 4 rounds to 60.4 kN", round(quarter / 100.0) * 100.0, 60400.0, 0.0);
        double sum = 0.0;
        for (int k = 0; k < 4; ++k) {
            double P = NAN;
            st = vtb_integrator_get_wheel(it, k, VTB_W_VERTICAL_FORCE, &P);
            char name[96];
            snprintf(name, sizeof name, "integrator: static P of wheel %d within 0.1%% of M g/4",
                     k + 1);
            CHECK_NEAR(name, P, quarter, 1e-3);
            sum += P;
        }
        CHECK_NEAR("integrator: sum of static wheel loads = M g", sum, mass * G_ACC, 1e-6);
        /* the integrator measures from the unloaded touching position: the
         * wheels sink by the Hertz compression y = (P/kH)^(2/3) on rigid
         * ground, and every body with them */
        double qi[ND], kH = NAN;
        vtb_contact_get(ct, VTB_CONTACT_KH, &kH);
        vtb_integrator_get_state(it, qi, NULL, NULL);
        double y = pow(P_expect / kH, 2.0 / 3.0);
        printf("Hertz compression under the static load: %.6g m\n", y);
        for (int k = 0; k < 4; ++k)
            CHECK_NEAR_Q("integrator: wheel z = -Hertz compression", qi[ZW(k)], -y, 1e-9);
        CHECK_NEAR("integrator: car body z = independent z_c - y", qi[ZC], q[ZC] - y, 1e-9);
        for (int j = 0; j < 2; ++j) {
            CHECK_NEAR("integrator: bogie z = independent z_t - y", qi[ZT(j)], q[ZT(j)] - y,
                       1e-9);
            CHECK_ABS("integrator: bogie pitch = independent", qi[THT(j)], q[THT(j)], 1e-12);
        }
        vtb_integrator_free(it);
        vtb_contact_free(ct);
        vtb_track_free(tr);
    }
    vtb_vehicle_free(veh);
    return check_summary("test_vehicle");
}
