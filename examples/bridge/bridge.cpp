/*
 * bridge: a bridge-analysis host embedding libvtbrake (docs/bridge.md).
 *
 * The host owns a 32 m simply supported prestressed-concrete box girder of
 * a Chinese double-track high-speed line, modelled by its first vertical
 * bending modes (sin shapes, modal damping) plus the rigid longitudinal
 * translation of the deck, restrained by the pier under the fixed bearing.
 * libvtbrake owns the vehicle and the rail: a long track with fixed ends
 * whose rail pads sit on the ground off the bridge and on the deck over it.
 *
 * Every step (staggered, the default), on the deck's supports only
 * (first .. first+count-1, found once by chainage):
 *   1. vtb_integrator_get_support_range()      support forces at t_n
 *   2. host Newmark step t_n -> t_n+1 with them as point loads
 *   3. vtb_integrator_update_support_motion()  deck motion at t_n+1 under
 *      the deck's rail supports (every other support keeps its own)
 *   4. vtb_integrator_advance(it, 1, &taken)   the host commits its step
 *      only if the library took it (taken == 1; 0 once stopped)
 * With --strong the host step of 2-3 is also redone inside every
 * vehicle/track iteration of the library (vtb_integrator_set_iteration_
 * callback) with the forces of the current iterate, until no support force
 * on the deck changes by more than --host-tol newtons.
 *
 *   bridge [--strong] [--plain] [--speed-kmh V] [--host-tol N] [--csv FILE]
 *
 * Prints the peak midspan deflection, the peak longitudinal bearing force,
 * the deck's energy account against the library's VTB_Q_ENERGY_INTERFACE_
 * WORK (the work the pads did on the deck) and the cost per step; writes
 * histories to a CSV file (plot it with plot_bridge.py).
 *
 * This is a host written from the public calls (docs/bridge.md).  For
 * decks as beams with bearings, piers, temperature and rail level without
 * writing a host, see libvtbstruct (docs/structures.md) and the case
 * file's `structures` (docs/cases.md).
 *
 * Bridge data (per double-track deck; see docs/bridge.md for the sources
 * and how far to trust them):
 *   span between bearings        L  = 32.0 m (nominal span; the standard
 *                                     girder is 32.6 m long, 31.5 m between
 *                                     bearing centres: 32 m keeps the
 *                                     example round, f1 moves by 3 %)
 *   mass per length              m  = 3.8e4 kg/m: girder about 26 t/m
 *                                     (a 32.6 m precast girder weighs about
 *                                     850 t) plus about 12 t/m of second-
 *                                     stage dead load (ballastless track,
 *                                     rails, walkways, parapets, cable
 *                                     troughs)
 *   bending stiffness            EI = 3.55e10 Pa x 11.0 m^4 = 3.9e11 N m^2
 *                                     (C50 concrete; I of the 3.05 m deep,
 *                                     12 m wide single-cell box section)
 *   first vertical frequency     f1 = pi/(2 L^2) sqrt(EI/m) = 4.9 Hz, in
 *                                     the 4-6 Hz band designed and measured
 *                                     for these girders
 *   modal damping                2 % (prestressed concrete, the usual
 *                                     value for these analyses)
 *   pier under the fixed bearing, longitudinal stiffness kb = 7.0e7 N/m
 *                                     (700 kN/cm, the order of the Chinese
 *                                     code's minimum pier-top stiffness for
 *                                     32 m double-track spans), 2 % damping
 * Share: libvtbrake models a half vehicle on ONE rail.  One train on one
 * track of the double-track deck puts its two half vehicles on the two
 * rails of that track; the closed box is stiff in torsion and bends as one
 * beam, so each half vehicle is paired with HALF the deck: m/2, EI/2, kb/2,
 * half the deck's longitudinal mass.  Frequencies are unchanged, and the
 * deflection is that of the whole vehicle on the whole deck (the second
 * track is empty; the torsion from the track's eccentricity is ignored).
 */
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "vtbrake.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

#define MUST(call)                                                                     \
    do {                                                                               \
        int s_ = (call);                                                               \
        if (s_ != VTB_OK) {                                                            \
            std::fprintf(stderr, "bridge: %s failed: %s\n", #call, vtb_strerror(s_));  \
            std::exit(1);                                                              \
        }                                                                              \
    } while (0)

/* ---------------------------------------------------------------------- */
/* The host structure: modal model of the deck                             */
/* ---------------------------------------------------------------------- */

struct Dof { /* one generalized coordinate, Newmark state */
    double q = 0.0, qd = 0.0, qdd = 0.0;
};

struct Deck {
    /* data (the share of the deck that carries the modelled rail) */
    double x0 = 150.0;        /* chainage of the fixed bearing (left end), m */
    double L = 32.0;          /* span between bearings, m */
    double mass = 0.5 * 3.8e4;           /* kg/m */
    double EI = 0.5 * 3.55e10 * 11.0;    /* N m^2 */
    double zeta = 0.02;                  /* modal damping ratio */
    double kb = 0.5 * 7.0e7;             /* pier under the fixed bearing, N/m */
    double zeta_b = 0.02;                /* its damping ratio */
    int nmodes = 5;

    /* derived */
    std::vector<double> m, c, k; /* per mode: modal mass, damping, stiffness */
    double mx = 0.0, cx = 0.0;   /* longitudinal: deck mass, bearing damping */
    double a0 = 0, a1 = 0, a2 = 0, a3 = 0, a4 = 0, a5 = 0, dt = 0, gamma = 0.5;

    /* state at t_n (committed) and at t_n+1 (trial) */
    std::vector<Dof> mode, mode_trial;
    Dof lon, lon_trial;

    /* rail supports on the deck: contiguous support indices */
    int first = 0, count = 0;
    std::vector<double> xi;           /* their position on the span, m */
    std::vector<double> phi;          /* phi_j(xi_s), mode-major */

    void setup(double dt_, double beta, double gamma_, const std::vector<double> &chainage)
    {
        dt = dt_;
        gamma = gamma_;
        a0 = 1.0 / (beta * dt * dt);
        a1 = gamma / (beta * dt);
        a2 = 1.0 / (beta * dt);
        a3 = 1.0 / (2.0 * beta) - 1.0;
        a4 = gamma / beta - 1.0;
        a5 = dt * (gamma / (2.0 * beta) - 1.0);
        m.assign(nmodes, 0.0);
        c.assign(nmodes, 0.0);
        k.assign(nmodes, 0.0);
        for (int j = 0; j < nmodes; ++j) {
            double beta_j = (j + 1) * kPi / L;
            double w = beta_j * beta_j * std::sqrt(EI / mass);
            m[j] = 0.5 * mass * L; /* integral of m sin^2 over the span */
            k[j] = m[j] * w * w;
            c[j] = 2.0 * zeta * m[j] * w;
        }
        mx = mass * L;
        cx = 2.0 * zeta_b * std::sqrt(kb * mx);
        mode.assign(nmodes, Dof());
        mode_trial = mode;
        /* supports on the deck, bearing to bearing */
        first = -1;
        count = 0;
        xi.clear();
        for (size_t s = 0; s < chainage.size(); ++s) {
            double x = chainage[s] - x0;
            if (x >= -1e-9 && x <= L + 1e-9) {
                if (first < 0) first = (int)s;
                xi.push_back(x);
                ++count;
            }
        }
        phi.assign((size_t)nmodes * count, 0.0);
        for (int j = 0; j < nmodes; ++j)
            for (int s = 0; s < count; ++s)
                phi[(size_t)j * count + s] = std::sin((j + 1) * kPi * xi[s] / L);
    }

    double frequency(int j) const { return std::sqrt(k[j] / m[j]) / (2.0 * kPi); }

    /* One Newmark step of m q'' + c q' + k q = Q from the committed state. */
    Dof newmark(const Dof &s, double mm, double cc, double kk, double Q) const
    {
        double keff = kk + a0 * mm + a1 * cc;
        double rhs = Q + mm * (a0 * s.q + a2 * s.qd + a3 * s.qdd) +
                     cc * (a1 * s.q + a4 * s.qd + a5 * s.qdd);
        Dof n;
        n.q = rhs / keff;
        n.qdd = a0 * (n.q - s.q) - a2 * s.qd - a3 * s.qdd;
        n.qd = s.qd + dt * ((1.0 - gamma) * s.qdd + gamma * n.qdd);
        return n;
    }

    /* Trial step t_n -> t_n+1 under the deck supports' forces fv (N,
     * positive pushing the deck down) and fl (N, positive pushing it
     * forward), count of them (the deck's supports). */
    void solve(const double *fv, const double *fl)
    {
        double fx = 0.0;
        for (int s = 0; s < count; ++s) fx += fl[s];
        for (int j = 0; j < nmodes; ++j) {
            double Q = 0.0;
            const double *p = &phi[(size_t)j * count];
            for (int s = 0; s < count; ++s) Q -= fv[s] * p[s]; /* z up */
            mode_trial[j] = newmark(mode[j], m[j], c[j], k[j], Q);
        }
        lon_trial = newmark(lon, mx, cx, kb, fx);
    }

    /* The step's damping work (trapezoidal: exact for Newmark's average
     * acceleration), then the trial state becomes the committed one. */
    double dissipated = 0.0;
    void commit()
    {
        for (int j = 0; j < nmodes; ++j) {
            double v = 0.5 * (mode[j].qd + mode_trial[j].qd);
            dissipated += c[j] * v * v * dt;
        }
        double v = 0.5 * (lon.qd + lon_trial.qd);
        dissipated += cx * v * v * dt;
        mode = mode_trial;
        lon = lon_trial;
    }

    /* Kinetic plus strain energy of the committed state, J. */
    double energy() const
    {
        double e = 0.5 * mx * lon.qd * lon.qd + 0.5 * kb * lon.q * lon.q;
        for (int j = 0; j < nmodes; ++j)
            e += 0.5 * m[j] * mode[j].qd * mode[j].qd + 0.5 * k[j] * mode[j].q * mode[j].q;
        return e;
    }

    /* Base motion of the trial state at every deck support. */
    void base_motion(double *z, double *zd, double *x, double *xd) const
    {
        for (int s = 0; s < count; ++s) {
            double w = 0.0, wd = 0.0;
            for (int j = 0; j < nmodes; ++j) {
                double p = phi[(size_t)j * count + s];
                w += p * mode_trial[j].q;
                wd += p * mode_trial[j].qd;
            }
            z[s] = w;
            zd[s] = wd;
            x[s] = lon_trial.q;
            xd[s] = lon_trial.qd;
        }
    }

    /* Vertical deflection (z up) of the committed state at span position s. */
    double deflection(double s) const
    {
        double w = 0.0;
        for (int j = 0; j < nmodes; ++j) w += std::sin((j + 1) * kPi * s / L) * mode[j].q;
        return w;
    }

    double bearing_force() const { return kb * lon.q + cx * lon.qd; }
};

/* ---------------------------------------------------------------------- */
/* Coupling                                                                */
/* ---------------------------------------------------------------------- */

struct Host {
    Deck deck;
    vtb_integrator *it = nullptr;
    int n_support = 0;
    std::vector<double> chainage;              /* all supports (set-up only) */
    std::vector<double> fv, fl;                /* the deck's supports */
    std::vector<double> fv_used, fl_used;      /* forces behind the motion set */
    std::vector<double> z, zd, x, xd;          /* deck supports */
    double host_tol = 1.0;                     /* N */
    long host_solves = 0;

    void read_forces()
    {
        MUST(vtb_integrator_get_support_range(it, deck.first, deck.count, nullptr, fv.data(),
                                              fl.data()));
    }

    /* Host step from the committed state with fv/fl, base motion set. */
    void solve_and_set()
    {
        deck.solve(fv.data(), fl.data());
        ++host_solves;
        deck.base_motion(z.data(), zd.data(), x.data(), xd.data());
        MUST(vtb_integrator_update_support_motion(it, deck.first, deck.count, z.data(), zd.data(),
                                                  x.data(), xd.data()));
        fv_used = fv;
        fl_used = fl;
    }
};

/* Strong coupling: inside each vehicle/track iteration, redo the host step
 * with the current iterate's support forces until they stop changing. */
extern "C" int strong_iteration(vtb_integrator *it, int iteration, void *user)
{
    (void)it;
    (void)iteration;
    Host *h = static_cast<Host *>(user);
    h->read_forces();
    double change = 0.0;
    for (int s = 0; s < h->deck.count; ++s) {
        change = std::fmax(change, std::fabs(h->fv[s] - h->fv_used[s]));
        change = std::fmax(change, std::fabs(h->fl[s] - h->fl_used[s]));
    }
    if (change <= h->host_tol) return 0; /* the motion set is consistent */
    h->solve_and_set();
    return 1;
}

struct Options {
    bool strong = false, plain = false, csv = true;
    double speed_kmh = 80.0, torque = 7000.0, host_tol = 1.0, grade = 0.0;
    int modes = 5, every = 5;
    std::string csv_path = "bridge.csv";
};

void usage(std::FILE *f)
{
    std::fputs(
        "usage: bridge [options]\n"
        "A half vehicle brakes to a stop on a 32 m simply supported box girder\n"
        "(modal host model) coupled to libvtbrake's long track.\n\n"
        "  --strong          strong coupling: iterate the host inside each step\n"
        "  --plain           no bridge: the plain long track (timing reference)\n"
        "  --host-tol N      strong coupling: support force tolerance, N (1)\n"
        "  --speed-kmh V     initial speed, km/h (80)\n"
        "  --torque-knm T    brake torque per wheel, kN m (7)\n"
        "  --modes N         vertical bending modes of the deck (5)\n"
        "  --csv FILE        history file (bridge.csv); --no-csv for none\n"
        "  --every N         write every N-th step to the CSV (5)\n",
        f);
}

bool parse(int argc, char **argv, Options &o)
{
    for (int a = 1; a < argc; ++a) {
        std::string s = argv[a];
        auto value = [&](double &v) {
            if (a + 1 >= argc) return false;
            char *end;
            v = std::strtod(argv[++a], &end);
            return *end == '\0' && std::isfinite(v);
        };
        double v;
        if (s == "--strong") o.strong = true;
        else if (s == "--plain") o.plain = true;
        else if (s == "--no-csv") o.csv = false;
        else if (s == "--csv" && a + 1 < argc) o.csv_path = argv[++a];
        else if (s == "--host-tol" && value(v) && v > 0) o.host_tol = v;
        else if (s == "--speed-kmh" && value(v) && v > 0 && v <= 400) o.speed_kmh = v;
        else if (s == "--torque-knm" && value(v) && v > 0) o.torque = 1e3 * v;
        else if (s == "--modes" && value(v) && v >= 1 && v <= 50) o.modes = (int)v;
        else if (s == "--every" && value(v) && v >= 1) o.every = (int)v;
        else if (s == "--help") {
            usage(stdout);
            std::exit(0);
        } else {
            std::fprintf(stderr, "bridge: bad argument %s\n", s.c_str());
            usage(stderr);
            return false;
        }
    }
    return true;
}

} // namespace

int main(int argc, char **argv)
{
    Options opt;
    if (!parse(argc, argv, opt)) return 2;

    Host h;
    Deck &deck = h.deck;
    deck.nmodes = opt.modes;
    h.host_tol = opt.host_tol;

    /* ---- vehicle, track, contact ---- */
    vtb_vehicle *veh;
    vtb_track *trk;
    vtb_contact *con;
    MUST(vtb_vehicle_create(&veh));
    MUST(vtb_track_create(VTB_TRACK_LONG, &trk));
    MUST(vtb_contact_create(&con));
    /* 300 m of track: ground, the span from 150 to 182 m, ground.  The
     * rail's ends (fixed) are far from the vehicle all the time. */
    const double track_length = 300.0;
    MUST(vtb_track_set(trk, VTB_TRACK_LENGTH, track_length));
    double mid = deck.x0 + 0.5 * deck.L;
    int mon_mid;
    MUST(vtb_track_add_monitor(trk, mid, &mon_mid)); /* rail at midspan */

    /* Where braking starts: the car body is to stop at midspan, so start
     * it the predicted braking distance before (the program prints it and
     * the stop: docs/bridge.md section 5, whose copy of the printout
     * scripts/check_docs.py checks): the vehicle runs onto the span slowly
     * and brakes on it for its last seconds, with all four wheels on the
     * span at the stop.  (From 185 km/h the stop is the paper case's, some
     * 570 m, README.md, so a vehicle braking at full speed crosses a 32 m
     * span in well under a second.)
     * Predicted mean deceleration with every wheel rolling (MODEL.md 9):
     * (4 T / Rw) / (M + 4 Jw / Rw^2). */
    double M, Rw, Jw;
    MUST(vtb_vehicle_total_mass(veh, &M));
    MUST(vtb_vehicle_get(veh, VTB_VEHICLE_RW, &Rw));
    MUST(vtb_vehicle_get(veh, VTB_VEHICLE_JW, &Jw));
    const double v0 = opt.speed_kmh / 3.6;
    const double decel = (4.0 * opt.torque / Rw) / (M + 4.0 * Jw / (Rw * Rw));
    const double x_start = mid - v0 * v0 / (2.0 * decel);
    if (x_start < 30.0) {
        std::fprintf(stderr, "bridge: braking distance too long for the 300 m track; "
                             "lower --speed-kmh\n");
        return 2;
    }

    MUST(vtb_integrator_create(veh, trk, con, &h.it));
    vtb_vehicle_free(veh);
    vtb_track_free(trk);
    vtb_contact_free(con);
    vtb_integrator *it = h.it;
    MUST(vtb_integrator_set_option(it, VTB_OPT_SPEED, v0));
    MUST(vtb_integrator_set_option(it, VTB_OPT_START_CHAINAGE, x_start));
    MUST(vtb_integrator_set_brake_torque(it, VTB_ALL_WHEELS, opt.torque));
    MUST(vtb_integrator_init(it));

    double dt, beta, gamma;
    MUST(vtb_integrator_get_option(it, VTB_OPT_DT, &dt));
    MUST(vtb_integrator_get_option(it, VTB_OPT_BETA, &beta));
    MUST(vtb_integrator_get_option(it, VTB_OPT_GAMMA, &gamma));

    /* ---- host set-up: supports on the deck ---- */
    MUST(vtb_integrator_support_count(it, &h.n_support));
    h.chainage.resize(h.n_support);
    MUST(vtb_integrator_get_support_range(it, 0, h.n_support, h.chainage.data(), nullptr, nullptr));
    deck.setup(dt, beta, gamma, h.chainage);
    h.fv.assign(deck.count, 0.0);
    h.fl.assign(deck.count, 0.0);
    h.z.resize(deck.count);
    h.zd.resize(deck.count);
    h.x.resize(deck.count);
    h.xd.resize(deck.count);
    h.fv_used = h.fv;
    h.fl_used = h.fl;
    if (opt.strong && !opt.plain) MUST(vtb_integrator_set_iteration_callback(it, strong_iteration, &h));

    const char *mode_name = opt.plain ? "plain track (no bridge)"
                            : opt.strong ? "strong coupling"
                                         : "staggered coupling";
    std::printf("bridge: %s\n", mode_name);
    std::printf("  deck: span %.1f m from chainage %.1f m, %d modes (f = ", deck.L, deck.x0,
                deck.nmodes);
    for (int j = 0; j < deck.nmodes; ++j)
        std::printf("%s%.2f", j ? ", " : "", deck.frequency(j));
    std::printf(" Hz), %d rail supports on it\n", deck.count);
    std::printf("  longitudinal: deck share %.0f t on a %.3g N/m bearing spring (%.2f Hz)\n",
                deck.mx / 1e3, deck.kb, std::sqrt(deck.kb / deck.mx) / (2.0 * kPi));
    std::printf("  vehicle: %.0f km/h, %.1f kN m a wheel, braking from chainage %.1f m "
                "(predicted stop at midspan %.1f m)\n",
                opt.speed_kmh, opt.torque / 1e3, x_start, mid);

    std::FILE *csv = nullptr;
    if (opt.csv) {
        csv = std::fopen(opt.csv_path.c_str(), "w");
        if (csv == nullptr) {
            std::perror(opt.csv_path.c_str());
            return 1;
        }
        std::fprintf(csv, "time_s,midspan_deflection_mm,rail_midspan_mm,bearing_force_kN,"
                          "deck_longitudinal_mm,deck_vertical_load_kN,deck_longitudinal_load_kN,"
                          "speed_m_s,chainage_m,creep_force_kN,iterations\n");
    }

    /* ---- the run ---- */
    double max_defl = 0.0, t_max_defl = 0.0, max_fb = 0.0, t_max_fb = 0.0;
    double max_fl_deck = 0.0;
    long steps = 0, iterations = 0;
    auto t_start = std::chrono::steady_clock::now();
    std::clock_t cpu_start = std::clock();
    const double t_end = 60.0;
    for (;;) {
        double t;
        MUST(vtb_integrator_get(it, VTB_Q_TIME, &t));
        if (t >= t_end) break;
        if (!opt.plain) {
            /* staggered exchange (also the predictor of the strong scheme):
             * forces at t_n -> host step -> deck motion at t_n+1 */
            h.read_forces();
            h.solve_and_set();
        }
        int64_t taken = 0;
        MUST(vtb_integrator_advance(it, 1, &taken));
        if (taken == 0) break; /* stopped: the host's trial step is not taken either */
        if (!opt.plain) {
            /* Strong: the callback may have refined the trial state; it
             * is what the library's accepted step was computed with. */
            deck.commit();
        }
        ++steps;
        double itn;
        MUST(vtb_integrator_get(it, VTB_Q_ITERATIONS, &itn));
        iterations += (long)itn;

        /* ---- outputs of the committed step ---- */
        double defl = -deck.deflection(0.5 * deck.L); /* positive downward */
        double fb = deck.bearing_force();
        if (defl > max_defl) max_defl = defl, t_max_defl = t + dt;
        if (std::fabs(fb) > std::fabs(max_fb)) max_fb = fb, t_max_fb = t + dt;
        double load_v = 0.0, load_l = 0.0; /* the rail's loads on the deck after the step */
        if (!opt.plain) {
            h.read_forces(); /* reading only: the next step's exchange reads the same */
            for (int s = 0; s < deck.count; ++s) {
                load_v += h.fv[s];
                load_l += h.fl[s];
            }
            if (std::fabs(load_l) > max_fl_deck) max_fl_deck = std::fabs(load_l);
        }
        if (csv != nullptr && steps % opt.every == 0) {
            double speed, xc, rail_mid, fcreep = 0.0, f;
            MUST(vtb_integrator_get(it, VTB_Q_SPEED, &speed));
            MUST(vtb_integrator_get(it, VTB_Q_CHAINAGE, &xc));
            MUST(vtb_integrator_get_monitor(it, mon_mid, VTB_M_VERTICAL_DISPLACEMENT, &rail_mid));
            for (int k = 0; k < VTB_NUM_WHEELS; ++k) {
                MUST(vtb_integrator_get_wheel(it, k, VTB_W_CREEP_FORCE, &f));
                fcreep += f;
            }
            std::fprintf(csv, "%.5f,%.6f,%.6f,%.5f,%.6f,%.4f,%.4f,%.5f,%.4f,%.4f,%d\n", t + dt,
                         1e3 * defl, -1e3 * rail_mid, 1e-3 * fb, 1e3 * deck.lon.q, 1e-3 * load_v,
                         1e-3 * load_l, speed, xc, 1e-3 * fcreep, (int)itn);
        }
    }
    auto t_stop = std::chrono::steady_clock::now();
    double wall = std::chrono::duration<double>(t_stop - t_start).count();
    double cpu = (double)(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    if (csv != nullptr) std::fclose(csv);

    double bd, bt, xc, residual, ke0, base_work, interface_work;
    MUST(vtb_integrator_get(it, VTB_Q_BRAKING_DISTANCE, &bd));
    MUST(vtb_integrator_get(it, VTB_Q_BRAKING_TIME, &bt));
    MUST(vtb_integrator_get(it, VTB_Q_CHAINAGE, &xc));
    MUST(vtb_integrator_get(it, VTB_Q_ENERGY_RESIDUAL, &residual));
    MUST(vtb_integrator_get(it, VTB_Q_ENERGY_INITIAL_KINETIC, &ke0));
    MUST(vtb_integrator_get(it, VTB_Q_ENERGY_BASE_WORK, &base_work));
    MUST(vtb_integrator_get(it, VTB_Q_ENERGY_INTERFACE_WORK, &interface_work));
    std::printf("  stop: braking distance %.1f m in %.2f s, car body at chainage %.2f m "
                "(%+.2f m from midspan)\n",
                bd, bt, xc, xc - mid);
    if (!opt.plain) {
        std::printf("  max midspan deflection   %.4f mm (downward) at t = %.3f s\n",
                    1e3 * max_defl, t_max_defl);
        std::printf("  peak bearing force       %.3f kN (longitudinal, on the fixed bearing) "
                    "at t = %.3f s\n",
                    1e-3 * max_fb, t_max_fb);
        std::printf("  peak longitudinal load on the deck from the rail %.3f kN "
                    "(braking force of the half vehicle %.1f kN)\n",
                    1e-3 * max_fl_deck, 1e-3 * 4.0 * opt.torque / Rw);
        std::printf("  final deck state: midspan %.4f mm down, bearing %.3f kN\n",
                    -1e3 * deck.deflection(0.5 * deck.L), 1e-3 * deck.bearing_force());
        double interface_work;
        MUST(vtb_integrator_get(it, VTB_Q_ENERGY_INTERFACE_WORK, &interface_work));
        const double account = deck.energy() + deck.dissipated;
        std::printf("  deck energy + damping %.6g J against the pads' work on it %.6g J "
                    "(VTB_Q_ENERGY_INTERFACE_WORK): %.2g of it\n",
                    account, interface_work,
                    interface_work != 0.0 ? (account - interface_work) / interface_work : 0.0);
    }
    std::printf("  energy residual %.3g J (%.2g of the initial kinetic energy), base work %.4g J "
                "(on the rail), interface work %.4g J (on the deck)\n",
                residual, residual / ke0, base_work, interface_work);
    std::printf("  cost: %ld steps, %.2f us CPU a step (wall %.2f us), %.3f vehicle/track "
                "iterations a step",
                steps, 1e6 * cpu / (double)steps, 1e6 * wall / (double)steps,
                (double)iterations / (double)steps);
    if (!opt.plain)
        std::printf(", %.3f host solves a step", (double)h.host_solves / (double)steps);
    std::printf("\n");
    if (csv != nullptr) std::printf("  histories: %s\n", opt.csv_path.c_str());
    double stopped;
    MUST(vtb_integrator_get(it, VTB_Q_STOPPED, &stopped));
    vtb_integrator_free(it);
    if (stopped == 0.0) {
        std::fprintf(stderr, "bridge: the vehicle did not stop within %.0f s\n", t_end);
        return 3;
    }
    return 0;
}
