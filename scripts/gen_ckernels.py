"""Write the compiled structural-error kernel, ``kinsym/fourbar/_cstructural.c``.

The expressions come from kinsym's own derivation
(:func:`kinsym.fourbar.derivation.fourbar_derivation`) and are printed by
sympy's C99 code printer: the coefficients of P, Q, R of the derived f (9a)
in cos phi1, sin phi1, 1, the steering direction of eq. (3a), the
Freudenstein solution ``phi2 = atan2(Q, P) + s acos(-R / |P, Q|)`` and the
structural error as one composed plane rotation. Each is checked against the
derivation at random points before it is printed. The loops around them (the
literal N_EVAL-point grid and the fast search with quadrature rules exact on
that grid) are the fixed C text below. The file's first lines carry the key
of the deriving source (as ``kinsym/_derived/*.json`` do).

    python scripts/gen_ckernels.py          # (re)write the C file
    python scripts/gen_ckernels.py --check  # exit 1 unless it is current
"""

from __future__ import annotations

import argparse
import hashlib
import math
import random
import sys
from pathlib import Path

import numpy as np
import sympy as sp
from sympy.printing.c import C99CodePrinter

from kinsym import cache
from kinsym.fourbar import derivation
from kinsym.symbols import moment_symbols, phi1, phi2, rho, x, y

TARGET = Path(__file__).resolve().parents[1] / "kinsym" / "fourbar" / "_cstructural.c"
NAME = "cstructural"


def key() -> str:
    """The deriving source (the derivation's modules) and this generator."""
    h = hashlib.sha256(cache.source_key(NAME, derivation._MODULES).encode())
    h.update(Path(__file__).read_bytes())
    return h.hexdigest()[:24]


def _linear(ex: sp.Expr, cs) -> list[sp.Expr]:
    """[coefficient of cs[0], of cs[1], rest] of ``ex``, linear in cs."""
    P = sp.Poly(ex, *cs)
    if P.total_degree() > 1:
        raise TypeError(f"{ex} is not linear in {cs}")
    return [P.coeff_monomial(cs[0]), P.coeff_monomial(cs[1]), P.coeff_monomial(1)]


def expressions() -> dict[str, object]:
    """The kernels' expressions, each checked against the derivation."""
    d = derivation.fourbar_derivation()
    cs = sp.symbols("c_phi1 s_phi1", real=True)
    on_cs = {sp.cos(phi1): cs[0], sp.sin(phi1): cs[1]}
    pqr = [d.P, d.Q, d.R]
    lin = [t for k in pqr for t in _linear(sp.expand(k).xreplace(on_cs), cs)]
    if lin and any(t.has(phi1) for t in lin):
        raise TypeError("P, Q, R are expected linear in cos phi1, sin phi1")
    if d.phi2.func != sp.atan2:
        raise TypeError("phi2 of eq. (3a) is expected as atan2(v, u)")
    v, u = (a.xreplace(on_cs) for a in d.phi2.args)
    sgn = sp.Symbol("sgn", real=True)
    P, Q, R = pqr
    freud = sp.atan2(Q, P) + sgn * sp.acos(-R / sp.sqrt(P**2 + Q**2))
    # the error phi2_linkage - phi2_steering as one rotation: the direction
    # (P, Q) turned back by the steering direction (u, v) and on by the branch
    # angle (cos = ratio, sin = sinb), composed as complex products
    Ps, Qs, us, vs, ratio, sinb = sp.symbols("P Q u v ratio sinb", real=True)
    I = sp.I
    back = sp.expand((Ps + I * Qs) * (us - I * vs))
    a, b = sp.Symbol("a", real=True), sp.Symbol("b", real=True)
    a_ex, b_ex = sp.re(back), sp.im(back)
    turn = sp.expand((a + I * b) * (ratio + I * sinb))
    turn_ex = sp.atan2(sp.im(turn), sp.re(turn))
    _check(d, lin, cs, (v, u), freud, sgn, (a_ex, b_ex, turn_ex),
           (Ps, Qs, us, vs, ratio, sinb, a, b))
    return {"lin": lin, "cs": cs, "dir": (v, u), "freud": freud, "sgn": sgn,
            "ab": (a_ex, b_ex), "turn": turn_ex}


def _check(d, lin, cs, vu, freud, sgn, turn, syms) -> None:
    """Each printed expression against the derivation at random points."""
    Ps, Qs, us, vs, ratio, sinb, a, b = syms
    f = sum(c * j for c, j in zip(d.f_coefficients, d.data, strict=True))
    rnd = random.Random(0)
    done = 0
    while done < 6:
        at = {phi1: sp.Rational(rnd.randint(-1400, 1400), 1000),
              x: sp.Rational(rnd.randint(-900, 900), 1000),
              y: sp.Rational(rnd.randint(100, 1500), 1000),
              rho: sp.Rational(rnd.randint(50, 3000), 1000)}
        cval = {cs[0]: sp.cos(at[phi1]), cs[1]: sp.sin(at[phi1])}
        Pv, Qv, Rv = (sp.N(k.xreplace(at), 30) for k in (d.P, d.Q, d.R))
        for k, val in enumerate((Pv, Qv, Rv)):
            rec = lin[3 * k] * cval[cs[0]] + lin[3 * k + 1] * cval[cs[1]] \
                + lin[3 * k + 2]
            if abs(sp.N(rec.xreplace(at), 30) - val) > 1e-25:
                raise ArithmeticError("P, Q, R coefficients do not rebuild P, Q, R")
        steer = sp.N(sp.atan2(*(e.xreplace(cval).xreplace(at) for e in vu)), 30)
        if abs(steer - sp.N(d.phi2.xreplace(at), 30)) > 1e-25:
            raise ArithmeticError("steering direction is not eq. (3a)")
        r = -Rv / sp.sqrt(Pv**2 + Qv**2)
        if abs(r) >= 1:
            continue  # does not assemble here: nothing to check
        for s in (1, -1):
            p2 = sp.N(freud.xreplace({**at, sgn: s}), 30)
            res = sp.N(f.xreplace({**at, phi2: p2}), 30)
            if abs(res) > 1e-20:
                raise ArithmeticError(f"the Freudenstein solution leaves f = {res}")
            sb = s * sp.sqrt(1 - r**2)
            uv = {us: sp.N(vu[1].xreplace(cval).xreplace(at), 30),
                  vs: sp.N(vu[0].xreplace(cval).xreplace(at), 30)}
            ab = {a: turn[0].xreplace({Ps: Pv, Qs: Qv, **uv}),
                  b: turn[1].xreplace({Ps: Pv, Qs: Qv, **uv})}
            e = sp.N(turn[2].xreplace({**ab, ratio: r, sinb: sb}), 30)
            want = p2 - steer
            want -= 2 * sp.pi * sp.floor(want / (2 * sp.pi) + sp.S.Half)
            if abs(e - sp.N(want, 30)) > 1e-20:
                raise ArithmeticError("the composed rotation is not the error")
        done += 1


def _c(ex, assign: str | None = None) -> str:
    return C99CodePrinter().doprint(ex, assign_to=assign)


def source() -> str:
    """The whole C file."""
    e = expressions()
    lin = "\n".join(f"    co[{i}] = {_c(t)};" for i, t in enumerate(e["lin"]))
    v, u = e["dir"]
    gen = {
        "@KEY@": key(),
        "@PQR_LIN@": lin,
        "@DIR_V@": _c(v),
        "@DIR_U@": _c(u),
        "@FREUD@": _c(e["freud"]),
        "@TURN_A@": _c(e["ab"][0]),
        "@TURN_B@": _c(e["ab"][1]),
        "@TURN@": _c(e["turn"]),
    }
    text = TEMPLATE
    for k, val in gen.items():
        text = text.replace(k, val)
    return text


TEMPLATE = r"""/* kinsym.fourbar._cstructural: structural error of steering four-bars.
 *
 * Generated by scripts/gen_ckernels.py from kinsym's sympy derivation (the
 * expressions between the GENERATED markers, printed by sympy's C99 code
 * printer); do not edit. Deriving-source key: @KEY@
 *
 * The definition is the literal grid: N_EVAL points uniform in phi1 over the
 * range (numpy.linspace, then radians), the assembly sign that gives
 * phi2 = 0 straight ahead, a point assembles where 1 - (R / |P, Q|)^2 >=
 * -1e-12, and rms and max of phi2_linkage - phi2_steering (eq. 3a) in
 * degrees (0 where the linkage does not assemble over the whole range).
 * The fast mode gives the same numbers from about 70-170 points: the rms
 * from quadrature rules on grid points, each exact on the grid's discrete
 * mean for polynomials up to its degree (32, 64, then 128; the caller
 * passes them), accepted at the first rule that agrees with the one before
 * to 1e-10 relative; the max and the minimum margin exactly on the grid, by
 * windows grown around the extrema of that rule's points until their best
 * point is interior. Where no two rules agree, the rms is below 1e-6 rad
 * (rounding noise), or any value is not finite, the literal loop runs.
 * Built without FMA contraction (-ffp-contract=off): results do not depend
 * on the CPU beyond libm's last bits.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define KEY "@KEY@"
#define MARGIN_TOL 1e-12 /* as kinsym.fourbar.structural */
#define RULE_TOL 1e-10
/* below this rms (rad) the rounding of each error value (~1e-16 rad) is no
   longer 1e-10 of it: the grid's rms is then its own noise, which only the
   literal loop reproduces */
#define RMS_FLOOR 1e-6
#define PI_ 3.141592653589793238462643383279502884
#define TWO_PI (2.0 * PI_)

/* ---- GENERATED from the derivation ---- */

/* P = co[0] cos phi1 + co[1] sin phi1 + co[2], Q: co[3..5], R: co[6..8];
   P cos phi2 + Q sin phi2 + R = 0 is the derived f of eq. (9a) */
static void pqr_lin(double x, double y, double *co)
{
@PQR_LIN@
}

/* the steering condition (3a): phi2 = atan2(v, u) */
static void phi2_dir(double c_phi1, double s_phi1, double rho, double *v,
                     double *u)
{
    *v = @DIR_V@;
    *u = @DIR_U@;
}

/* the Freudenstein solution: the output angle for the input angle phi1 */
static double freudenstein(double phi1, double x, double y, double sgn)
{
    return @FREUD@;
}

/* phi2_linkage - phi2_steering as one rotation */
static double turn(double P, double Q, double u, double v, double ratio,
                   double sinb)
{
    double a = @TURN_A@;
    double b = @TURN_B@;
    return @TURN@;
}

/* ---- end GENERATED ---- */

static double wrap(double a) { return a - TWO_PI * rint(a / TWO_PI); }

static double clip1(double r) /* NaN stays NaN, as numpy.clip */
{
    return r < -1.0 ? -1.0 : (r > 1.0 ? 1.0 : r);
}

typedef struct {
    double co[9];
    double sgn, rho, lo, hi, step;
    Py_ssize_t n;
} Case;

/* the assembly sign: the branch that gives phi2 = 0 at phi1 = 0 */
static double assembly_sign(const double *co)
{
    double P = co[0] * 1.0 + co[1] * 0.0 + co[2];
    double Q = co[3] * 1.0 + co[4] * 0.0 + co[5];
    double R = co[6] * 1.0 + co[7] * 0.0 + co[8];
    double c0 = atan2(Q, P);
    double h0 = acos(clip1(-R / hypot(P, Q)));
    return fabs(wrap(c0 + h0)) <= fabs(wrap(c0 - h0)) ? 1.0 : -1.0;
}

static void setup(Case *k, double x, double y, double rho, double lo, double hi,
                  Py_ssize_t n)
{
    pqr_lin(x, y, k->co);
    k->sgn = assembly_sign(k->co);
    k->rho = rho;
    k->lo = lo;
    k->hi = hi;
    k->n = n;
    k->step = n > 1 ? (hi - lo) / (double)(n - 1) : 0.0;
}

/* grid point i: the error (rad) and the assembly margin 1 - (R/|P,Q|)^2 */
static void point(const Case *k, Py_ssize_t i, double *err, double *margin)
{
    double deg = (k->n > 1 && i == k->n - 1) ? k->hi : (double)i * k->step + k->lo;
    double phi = deg * (PI_ / 180.0);
    double c = cos(phi), s = sin(phi), v, u;
    const double *co = k->co;
    double P = c * co[0] + s * co[1] + co[2];
    double Q = c * co[3] + s * co[4] + co[5];
    double R = c * co[6] + s * co[7] + co[8];
    double ratio = -(R / sqrt(P * P + Q * Q));
    double sinb, t;
    phi2_dir(c, s, k->rho, &v, &u);
    *margin = 1.0 - ratio * ratio;
    ratio = clip1(ratio);
    t = 1.0 - ratio * ratio;
    sinb = sqrt(t > 0.0 ? t : 0.0) * k->sgn;
    *err = turn(P, Q, u, v, ratio, sinb);
}

typedef struct {
    Py_ssize_t n, pad;
    double *sq;           /* literal: err^2 padded to a power of two */
    double *e, *m;        /* fast: memo of err and margin per grid point */
    unsigned char *seen;
    Py_ssize_t *touched;
    Py_ssize_t nt, evals;
    int bad;              /* a non-finite value was met */
} Work;

static int work_init(Work *w, Py_ssize_t n)
{
    Py_ssize_t pad = 1;
    memset(w, 0, sizeof *w);
    while (pad < n)
        pad <<= 1;
    w->n = n;
    w->pad = pad;
    w->sq = malloc(sizeof(double) * (size_t)pad);
    w->e = malloc(sizeof(double) * (size_t)n);
    w->m = malloc(sizeof(double) * (size_t)n);
    w->seen = calloc((size_t)n, 1);
    w->touched = malloc(sizeof(Py_ssize_t) * (size_t)n);
    return w->sq && w->e && w->m && w->seen && w->touched;
}

static void work_free(Work *w)
{
    free(w->sq);
    free(w->e);
    free(w->m);
    free(w->seen);
    free(w->touched);
}

/* the literal loop: every grid point; the sum of squares in the fixed
   pairwise order of kinsym.fourbar.structural._row_sum */
static void literal(const Case *k, Work *w, unsigned char *ok, double *rms,
                    double *mx)
{
    Py_ssize_t i, n = k->n, size = w->pad;
    int all = 1;
    double top = 0.0, err, margin;
    for (i = 0; i < n; i++) {
        point(k, i, &err, &margin);
        if (!(margin >= -MARGIN_TOL))
            all = 0;
        w->sq[i] = err * err;
        if (fabs(err) > top)
            top = fabs(err);
    }
    w->evals += n;
    if (!all) {
        *ok = 0;
        *rms = 0.0;
        *mx = 0.0;
        return;
    }
    for (i = n; i < size; i++)
        w->sq[i] = 0.0;
    while (size > 1) {
        Py_ssize_t h = size / 2;
        for (i = 0; i < h; i++)
            w->sq[i] = w->sq[i] + w->sq[i + h];
        size = h;
    }
    *ok = 1;
    *rms = sqrt(w->sq[0] / (double)n) * (180.0 / PI_);
    *mx = top * (180.0 / PI_);
}

static void get(const Case *k, Work *w, Py_ssize_t i, double *err, double *margin)
{
    if (!w->seen[i]) {
        point(k, i, &w->e[i], &w->m[i]);
        w->seen[i] = 1;
        w->touched[w->nt++] = i;
        w->evals++;
        if (!isfinite(w->e[i]) || !isfinite(w->m[i]))
            w->bad = 1;
    }
    *err = w->e[i];
    *margin = w->m[i];
}

static double score(const Case *k, Work *w, Py_ssize_t i, int minimise_margin)
{
    double e, m;
    get(k, w, i, &e, &m);
    return minimise_margin ? -m : fabs(e);
}

/* the best score over a window of the grid around `start` (within the
   coarse neighbours left..right), grown by `grow` points on the side where
   its best point sits until that point is interior or at the grid's end: a
   local extremum of the grid itself */
static double climb(const Case *k, Work *w, Py_ssize_t start, Py_ssize_t left,
                    Py_ssize_t right, int minimise_margin)
{
    const Py_ssize_t grow = 4;
    Py_ssize_t lo = start - 2 < left ? left : start - 2;
    Py_ssize_t hi = start + 2 > right ? right : start + 2;
    for (;;) {
        Py_ssize_t i, at = lo;
        double best = score(k, w, lo, minimise_margin);
        for (i = lo + 1; i <= hi; i++) {
            double sc = score(k, w, i, minimise_margin);
            if (sc > best) {
                best = sc;
                at = i;
            }
        }
        if (w->bad)
            return best;
        if (at == lo && lo > 0)
            lo = lo - grow < 0 ? 0 : lo - grow;
        else if (at == hi && hi < k->n - 1)
            hi = hi + grow > k->n - 1 ? k->n - 1 : hi + grow;
        else
            return best;
    }
}

/* where a parabola through the three coarse points peaks, on the grid */
static Py_ssize_t vertex(const double *node, const double *f, int j, int m)
{
    double x0, x1, x2, f0, f1, f2, num, den, t;
    if (j == 0 || j == m - 1)
        return (Py_ssize_t)node[j];
    x0 = node[j - 1], x1 = node[j], x2 = node[j + 1];
    f0 = f[j - 1], f1 = f[j], f2 = f[j + 1];
    num = (x1 - x0) * (x1 - x0) * (f1 - f2) - (x1 - x2) * (x1 - x2) * (f1 - f0);
    den = (x1 - x0) * (f1 - f2) - (x1 - x2) * (f1 - f0);
    if (!(den != 0.0) || !isfinite(num / den))
        return (Py_ssize_t)x1;
    t = x1 - 0.5 * num / den;
    if (t < x0)
        t = x0;
    if (t > x2)
        t = x2;
    return (Py_ssize_t)floor(t + 0.5);
}

#define MAX_NODES 1025
/* the grid index of coarse node j, clamped to the nodes */
#define NB(j) ((Py_ssize_t)node[(j) < 0 ? 0 : ((j) > m - 1 ? m - 1 : (j))])

/* the fast mode; returns 0 where the literal loop must decide */
static int fast(const Case *k, Work *w, const double *nodes,
                const double *weights, const double *sizes, int levels,
                unsigned char *ok, double *rms, double *mx)
{
    double a[MAX_NODES], mg[MAX_NODES], r = 0.0, r_prev = 0.0, top = 0.0;
    const double *node = nodes;
    int j, m = 0, lv, accepted = 0;
    Py_ssize_t off = 0;
    for (lv = 0; lv < levels && !accepted; lv++) {
        double s = 0.0;
        node = nodes + off;
        m = (int)sizes[lv];
        for (j = 0; j < m; j++) {
            double e;
            get(k, w, (Py_ssize_t)node[j], &e, &mg[j]);
            if (w->bad)
                return 0;
            if (!(mg[j] >= -MARGIN_TOL)) { /* a grid point that does not assemble */
                *ok = 0;
                *rms = 0.0;
                *mx = 0.0;
                return 1;
            }
            a[j] = fabs(e);
            s += weights[off + j] * (e * e);
        }
        off += m;
        if (!(s >= 0.0))
            return 0;
        r = sqrt(s);
        accepted = lv > 0 && fabs(r - r_prev) <= RULE_TOL * r;
        r_prev = r;
    }
    if (!accepted || !(r >= RMS_FLOOR))
        return 0;
    /* the grid's minimum margin: from every coarse local minimum */
    for (j = 0; j < m; j++) {
        if ((j > 0 && mg[j] > mg[j - 1]) || (j < m - 1 && mg[j] > mg[j + 1]))
            continue;
        if (!(-climb(k, w, vertex(node, mg, j, m), NB(j - 1), NB(j + 1), 1)
              >= -MARGIN_TOL)) {
            if (w->bad)
                return 0;
            *ok = 0;
            *rms = 0.0;
            *mx = 0.0;
            return 1;
        }
        if (w->bad)
            return 0;
    }
    /* the grid's maximum |error|: from every coarse local maximum */
    for (j = 0; j < m; j++) {
        double best;
        if ((j > 0 && a[j] < a[j - 1]) || (j < m - 1 && a[j] < a[j + 1]))
            continue;
        best = climb(k, w, vertex(node, a, j, m), NB(j - 1), NB(j + 1), 0);
        if (w->bad)
            return 0;
        if (best > top)
            top = best;
    }
    *ok = 1;
    *rms = r * (180.0 / PI_);
    *mx = top * (180.0 / PI_);
    return 1;
}

static void forget(Work *w)
{
    Py_ssize_t i;
    for (i = 0; i < w->nt; i++)
        w->seen[w->touched[i]] = 0;
    w->nt = 0;
    w->bad = 0;
}

/* ------------------------------------------------------------------------ */
/* Python interface: contiguous buffers in and out, the GIL released around
   the loop (no Python object is touched inside it) */

static int grab(PyObject *o, Py_buffer *b, int writable, const char *kinds,
                Py_ssize_t itemsize, const char *name)
{
    int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(o, b, flags) < 0)
        return 0;
    if (b->itemsize != itemsize || !b->format || !strchr(kinds, b->format[0])
        || b->format[1] != '\0') {
        PyErr_Format(PyExc_TypeError, "%s: expected a contiguous array of "
                     "format %s, itemsize %zd", name, kinds, itemsize);
        PyBuffer_Release(b);
        return 0;
    }
    return 1;
}

#define N_BUF 13

static PyObject *py_structural(PyObject *self, PyObject *args)
{
    static const char *names[N_BUF] = {"x", "y", "rho", "lo", "hi", "nodes",
                                       "weights", "sizes", "ok", "rms", "max",
                                       "evals", "fallbacks"};
    PyObject *obj[N_BUF];
    Py_buffer buf[N_BUF];
    Py_ssize_t n_eval, count = 0, i;
    int mode, got = 0, fail = 0, levels = 0;
    (void)self;
    if (!PyArg_ParseTuple(args, "OOOOOniOOOOOOOO", &obj[0], &obj[1], &obj[2],
                          &obj[3], &obj[4], &n_eval, &mode, &obj[5], &obj[6],
                          &obj[7], &obj[8], &obj[9], &obj[10], &obj[11],
                          &obj[12]))
        return NULL;
    if (n_eval < 1) {
        PyErr_SetString(PyExc_ValueError, "n_eval must be >= 1");
        return NULL;
    }
    for (got = 0; got < N_BUF; got++) {
        int out = got >= 8;
        if (!grab(obj[got], &buf[got], out, got == 8 ? "?B" : "d",
                  got == 8 ? 1 : 8, names[got]))
            goto done;
    }
    count = buf[0].len / 8;
    for (i = 0; i < N_BUF; i++) {
        Py_ssize_t len = buf[i].len / buf[i].itemsize;
        if ((i < 5 || i >= 8) && i != 12 && len != count) {
            PyErr_Format(PyExc_ValueError, "%s has %zd items, x has %zd",
                         names[i], len, count);
            goto done;
        }
    }
    if (buf[12].len / 8 != 1) {
        PyErr_SetString(PyExc_ValueError, "fallbacks must hold one item");
        goto done;
    }
    if (mode == 1) {
        const double *node = buf[5].buf, *size = buf[7].buf;
        Py_ssize_t total = 0, j;
        levels = (int)(buf[7].len / 8);
        for (i = 0; i < levels; i++) {
            if (!(size[i] >= 3 && size[i] <= MAX_NODES && size[i] == floor(size[i])))
                break;
            for (j = total + 1; j < total + (Py_ssize_t)size[i]; j++)
                if (!(node[j] > node[j - 1]))
                    break;
            if (j < total + (Py_ssize_t)size[i] || !(node[total] >= 0)
                || !(node[j - 1] <= (double)(n_eval - 1)))
                break;
            total += (Py_ssize_t)size[i];
        }
        if (levels < 2 || i < levels || total != buf[5].len / 8
            || total != buf[6].len / 8) {
            PyErr_SetString(PyExc_ValueError, "nodes, weights, sizes: expected "
                            ">= 2 levels of 3..1025 increasing grid indices "
                            "each, with one weight per node");
            goto done;
        }
    }
    {
        const double *x = buf[0].buf, *y = buf[1].buf, *rho = buf[2].buf,
                     *lo = buf[3].buf, *hi = buf[4].buf, *nodes = buf[5].buf,
                     *weights = buf[6].buf, *sizes = buf[7].buf;
        unsigned char *ok = buf[8].buf;
        double *rms = buf[9].buf, *mx = buf[10].buf, *evals = buf[11].buf;
        double *fallbacks = buf[12].buf;
        Py_BEGIN_ALLOW_THREADS
        Work w;
        if (!work_init(&w, n_eval)) {
            fail = 1;
        } else {
            for (i = 0; i < count; i++) {
                Case k;
                Py_ssize_t before = w.evals;
                setup(&k, x[i], y[i], rho[i], lo[i], hi[i], n_eval);
                if (mode != 1
                    || !fast(&k, &w, nodes, weights, sizes, levels, &ok[i],
                             &rms[i], &mx[i])) {
                    if (mode == 1)
                        fallbacks[0] += 1.0;
                    literal(&k, &w, &ok[i], &rms[i], &mx[i]);
                }
                forget(&w);
                evals[i] = (double)(w.evals - before);
            }
        }
        work_free(&w);
        Py_END_ALLOW_THREADS
    }
    if (fail)
        PyErr_NoMemory();
done:
    for (i = 0; i < got; i++)
        PyBuffer_Release(&buf[i]);
    if (PyErr_Occurred())
        return NULL;
    Py_RETURN_NONE;
}

static PyObject *py_output_angle(PyObject *self, PyObject *args)
{
    PyObject *po, *oo;
    Py_buffer pb, ob;
    double x, y, sgn;
    Py_ssize_t i, n;
    (void)self;
    if (!PyArg_ParseTuple(args, "OdddO", &po, &x, &y, &sgn, &oo))
        return NULL;
    if (!grab(po, &pb, 0, "d", 8, "phi1"))
        return NULL;
    if (!grab(oo, &ob, 1, "d", 8, "out")) {
        PyBuffer_Release(&pb);
        return NULL;
    }
    n = pb.len / 8;
    if (ob.len / 8 != n) {
        PyErr_SetString(PyExc_ValueError, "out must be as long as phi1");
    } else {
        const double *p = pb.buf;
        double *o = ob.buf;
        for (i = 0; i < n; i++)
            o[i] = wrap(freudenstein(p[i], x, y, sgn));
    }
    PyBuffer_Release(&pb);
    PyBuffer_Release(&ob);
    if (PyErr_Occurred())
        return NULL;
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    {"structural", py_structural, METH_VARARGS,
     "structural(x, y, rho, lo, hi, n_eval, mode, nodes, weights, sizes, ok, "
     "rms, max, evals, fallbacks): the structural error of each linkage (mode "
     "0: the literal grid, 1: fast with the literal loop where it cannot "
     "decide)"},
    {"output_angle", py_output_angle, METH_VARARGS,
     "output_angle(phi1, x, y, sign, out): the Freudenstein solution phi2 "
     "(rad, wrapped into [-pi, pi]) at every phi1 (rad)"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_cstructural",
                                    "The compiled structural error (generated "
                                    "from kinsym's derivation).", -1, methods,
                                    NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__cstructural(void)
{
    PyObject *mod = PyModule_Create(&module);
    if (mod && PyModule_AddStringConstant(mod, "KEY", KEY) < 0) {
        Py_DECREF(mod);
        return NULL;
    }
    return mod;
}
"""


# --------------------------------------------------------------------------
# the compiled float64 engine stages, kinsym/fourbar/_cengine.c

ENGINE_TARGET = TARGET.with_name("_cengine.c")
ENGINE_NAME = "cengine"
#: the numpy reference stages whose arithmetic the C text follows step by step
#: (a change there changes the key: --check then asks for the C to follow)
ENGINE_STAGES = ("kinsym.fourbar.engine.data", "kinsym.fourbar.engine.moments",
                 "kinsym.fourbar.engine.octic", "kinsym.fourbar.engine.xcubic",
                 "kinsym.fourbar.engine.polish", "kinsym.fourbar.engine.kind",
                 "kinsym.fourbar.certify", "kinsym.fourbar.eft")


def engine_key() -> str:
    """The deriving source, the reference stages and this generator."""
    import importlib

    h = hashlib.sha256(cache.source_key(ENGINE_NAME, derivation._MODULES).encode())
    for name in ENGINE_STAGES:
        h.update(Path(importlib.import_module(name).__file__).read_bytes())
    h.update(Path(__file__).read_bytes())
    return h.hexdigest()[:24]


class _Printer(C99CodePrinter):
    """C99 with the numpy kernels' operations: a square is one product (numpy's
    ``x**2`` is ``square``), a power -1 one division (``reciprocal``); other
    integer powers stay libm's ``pow``, as numpy's ``power`` calls it."""

    def _print_Pow(self, expr):
        e = expr.exp
        if e == 2:
            b = self._print(expr.base)
            return f"(({b})*({b}))"
        if e == -1:
            return f"(1.0/({self._print(expr.base)}))"
        return super()._print_Pow(expr)


def _cp(ex) -> str:
    return _Printer().doprint(ex)


def _assign(exprs, out: str = "o", *, cse: bool = False) -> str:
    """C statements out[i] = exprs[i] (with sympy's cse, as lambdify's)."""
    lines = []
    if cse:
        reps, exprs = sp.cse(list(exprs))
        lines += [f"    const double {s} = {_cp(e)};" for s, e in reps]
    lines += [f"    {out}[{i}] = {_cp(e)};" for i, e in enumerate(exprs)]
    return "\n".join(lines)


def _hex(v: float) -> str:
    return float(v).hex()


def error_constant_expressions() -> dict[str, object]:
    """The expressions of kinsym.fourbar.lambdified.derived_error_constants:
    per J of (9b) dJ/dphi1, dJ/dphi2 and the forward-error bounds of the
    kernels of J, dJ/dphi1, dJ/dphi2 and hat(dJ/dphi2); the slopes of (3a);
    S2."""
    from kinsym.fourbar import lambdified as lam
    from kinsym.fourbar.derive_bound import data_bound

    d = derivation.fourbar_derivation()
    b = data_bound()
    out = []
    for J, d1, d2 in zip(d.data, *b.first, strict=True):
        for ex in (J, d1, d2):
            lam._trig_args(ex)
        (_hj, ej), (_h1, e1), (h2, e2) = (lam._forward_error(ex) for ex in (J, d1, d2))
        out += [d1, d2, ej, e1, e2, h2]
    S2 = max(lam._abs_bound(e) for e in b.second)
    V, U = sp.symbols("v_phi2 u_phi2", real=True)
    v, u = d.phi2.args
    on_vu = {v: V, u: U, sp.sin(phi1): V}
    slope, drho = (ex.xreplace(on_vu) for ex in (b.slope, b.drho))
    return {"bound": out, "S2": float(S2), "slope": [slope, drho]}


def _csr(name: str, idx_r: np.ndarray, coef_r: np.ndarray, n_mono: int) -> list[str]:
    """A table's rows in the natural slot order (certify stores them at the
    bit-reversal of their slot), padding dropped: START, IDX, COEF."""
    rows, T = coef_r.shape
    bits = int(math.log2(T))
    rev = np.array([int(format(j, f"0{bits}b")[::-1], 2) if bits else 0
                    for j in range(T)])
    idx = idx_r.reshape(rows, T)[:, rev]
    coef = coef_r[:, rev]
    start, flat_i, flat_c = [0], [], []
    for k in range(rows):
        real = idx[k] < n_mono
        n = int(real.sum())
        if not np.all(real[:n]) or np.any(coef[k, n:]):
            raise TypeError(f"{name}: padding is not the tail of row {k}")
        flat_i += [int(v) for v in idx[k, :n]]
        flat_c += [float(v) for v in coef[k, :n]]
        start.append(len(flat_i))
    starts, idxs = ", ".join(map(str, start)), ", ".join(map(str, flat_i))
    return [f"static const int {name}_START[{rows + 1}] = {{{starts}}};",
            f"static const int {name}_IDX[{len(flat_i)}] = {{{idxs}}};",
            f"static const double {name}_COEF[{len(flat_c)}] = "
            f"{{{', '.join(repr(v) for v in flat_c)}}};",
            f"#define {name}_SLOTS {T}"]


def _int_table(name: str, a: np.ndarray) -> str:
    body = ", ".join("{" + ", ".join(str(int(v)) for v in row) + "}" for row in a)
    return f"static const int {name}[{a.shape[0]}][{a.shape[1]}] = {{{body}}};"


def engine_tables() -> str:
    """The derived octic's monomial table and its gradient's (certify's own,
    from the derivation's integer terms) and the stages' constants."""
    from kinsym.fourbar import certify

    trip, pair, idx, coef, gamma = certify._monomial_table()
    gtrip, gduo, gpair, gidx, gcoef, ggamma = certify._gradient_table()
    out = [_int_table("OCT_TRIP", trip), _int_table("OCT_PAIR", pair),
           f"#define OCT_NTRIP {trip.shape[0]}", f"#define OCT_NMONO {pair.shape[0]}",
           *_csr("OCT", idx, coef, pair.shape[0]),
           f"#define OCT_GAMMA {_hex(gamma)}",
           "static const double OCT_ABSCOEF[9] = {"
           + ", ".join(_hex(v) for v in np.abs(coef).sum(axis=1)) + "};",
           _int_table("GR_TRIP", gtrip), _int_table("GR_DUO", gduo),
           _int_table("GR_PAIR", gpair), f"#define GR_NTRIP {gtrip.shape[0]}",
           f"#define GR_NDUO {gduo.shape[0]}", f"#define GR_NMONO {gpair.shape[0]}",
           *_csr("GR", gidx, gcoef, gpair.shape[0]),
           f"#define GR_GAMMA {_hex(ggamma)}"]
    u = 2.0**-53
    out.append(f"#define GR_GTOT {_hex((ggamma + 24 * u / (1 - 24 * u)) * 1.01)}")
    return "\n".join(out)


def engine_constants() -> str:
    from kinsym.fourbar import certify
    from kinsym.fourbar.engine import data as edata
    from kinsym.fourbar.engine import kind, polish, xcubic

    cst = error_constant_expressions()
    vals = {**{f"COMMON1_{i}": v for i, v in enumerate(edata.COMMON1)},
            "COMMON2": edata.COMMON2, "S2": cst["S2"],
            "X_KEEP_REL": xcubic.X_KEEP[0], "X_KEEP_ABS": xcubic.X_KEEP[1],
            "SAME_POINT": polish.SAME_POINT, "ORIGIN": polish.ORIGIN,
            "KIND_DOUBT": kind.KIND_DOUBT, "DEGENERATE": kind.DEGENERATE}
    lines = [f"#define {k} {_hex(v)}" for k, v in vals.items()]
    lines.append(f"#define NEWTON_ITERS {int(polish.NEWTON_ITERS)}")
    lines.append(f"#define SNAP {_hex(certify.SNAP)}")
    return "\n".join(lines)


def engine_source() -> str:
    """The whole engine C file."""
    d = derivation.fourbar_derivation()
    cst = error_constant_expressions()
    cs = sp.symbols("c_phi1 s_phi1", real=True)
    on_cs = {sp.cos(phi1): cs[0], sp.sin(phi1): cs[1]}
    M = moment_symbols()
    moms = "\n".join(f"    const double {m} = M[{i}];" for i, m in enumerate(M))
    gen = {
        "@KEY@": engine_key(),
        "@PHI2@": _cp(d.phi2),
        "@DATA@": _assign(d.data, "W"),
        "@DIR@": _assign([a.xreplace(on_cs) for a in d.phi2.args]),
        "@SLOPE@": _assign(cst["slope"]),
        "@BOUND@": _assign(cst["bound"]),
        "@MOMENTS@": moms,
        "@CUBICS@": _assign([d.p1, d.p2, d.p3, d.p4, d.q1, d.q2, d.q3, d.q4]),
        "@NEWTON@": _assign([d.gx, d.gy, d.hxx, d.hxy, d.hyy], cse=True),
        "@GRAD@": _assign([d.gx, d.gy], cse=True),
        "@HESS@": _assign([d.hxx, d.hxy, d.hyy], cse=True),
        "@FC@": _assign(list(d.f_coefficients)),
        "@CONSTANTS@": engine_constants(),
        "@TABLES@": engine_tables(),
    }
    text = ENGINE_TEMPLATE
    for k, val in gen.items():
        text = text.replace(k, val)
    return text


ENGINE_TEMPLATE = r"""/* kinsym.fourbar._cengine: the float64 engine stages, per case.
 *
 * Generated by scripts/gen_ckernels.py from kinsym's sympy derivation (the
 * expressions and tables between the GENERATED markers, printed by sympy's
 * C99 code printer and read from the derived octic's integer terms); do not
 * edit. Deriving-source key: @KEY@
 *
 * The same arithmetic, in the same order, as the numpy reference stages of
 * kinsym.fourbar.engine (data.py, moments.py, octic.py and the monomial
 * tables of certify.py): the data (3a), (9b) with the a-priori bounds of
 * their rounding, the compensated moments (10) with their bounds, the octic
 * (16) with its rigorous error bound (its own rounding plus the data's,
 * mapped through the octic's gradient with a second-order remainder); then
 * x from the cubics (12)-(13), Newton on (11), the kind from the Hessian and
 * z from the data (10a); and the octic's roots with their inclusion discs
 * (certify.disc_roots' discs around Aberth-Ehrlich centres). Cases it
 * cannot decide are the caller's (the Python tiers: the discs around
 * LAPACK's centres, then double-double and exact ones, the Arb rerun).
 * Built without FMA contraction (-ffp-contract=off).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define KEY "@KEY@"
#define U_ 0x1p-53
#define TINY 0x1p-1070
#define LIFT 0x1p20
#define POINTS 2048
#define RAD_ (3.141592653589793238462643383279502884 / 180.0)

/* ---- GENERATED from the derivation ---- */

static double phi2_of(double phi1, double rho)
{
    return @PHI2@;
}

static void data4(double phi1, double phi2, double *W)
{
@DATA@
}

static void dir2(double c_phi1, double s_phi1, double rho, double *o)
{
@DIR@
}

static void slope2(double v_phi2, double u_phi2, double *o)
{
@SLOPE@
}

static void bound24(double phi1, double phi2, double *o)
{
@BOUND@
}

static void cubics8(double y, const double *M, double *o)
{
@MOMENTS@
@CUBICS@
}

static void newton5(double x, double y, const double *M, double *o)
{
@MOMENTS@
@NEWTON@
}

static void grad2(double x, double y, const double *M, double *o)
{
@MOMENTS@
@GRAD@
}

static void hess3(double x, double y, const double *M, double *o)
{
@MOMENTS@
@HESS@
}

static void fc4(double x, double y, double *o)
{
@FC@
}

@CONSTANTS@

@TABLES@

/* ---- end GENERATED ---- */

/* data.py's pairwise_sum: adjacent pairs, an odd tail plus a zero, in place */
static double pw(double *a, Py_ssize_t n)
{
    if (n <= 0)
        return 0.0;
    while (n > 1) {
        Py_ssize_t k, h = n / 2;
        for (k = 0; k < h; k++)
            a[k] = a[2 * k] + a[2 * k + 1];
        if (n % 2) {
            a[h] = a[n - 1] + 0.0;
            h++;
        }
        n = h;
    }
    return a[0];
}

/* one row of a monomial table: the complete pairwise tree of `slots` slots
   (zeros past the row's terms) of mono * coef, and of |mono * coef| */
static void table_row(const double *mono, int start, int end, const int *idx,
                      const double *coef, int slots, double *tmp, double *tmpa,
                      double *out, double *outa)
{
    int j, n = end - start, full = 1;
    for (j = 0; j < n; j++) {
        double t = mono[idx[start + j]] * coef[start + j];
        if (out)
            tmp[j] = t;
        tmpa[j] = fabs(t);
    }
    while (full < n)
        full <<= 1;
    if (out)
        *out = pw(tmp, n);
    *outa = pw(tmpa, n);
    if (full < slots || n == 0) {
        if (out)
            *out = *out + 0.0;
        *outa = *outa + 0.0;
    }
}

/* certify._octic_terms for one case: r (9) and the sums of |terms| (9) */
static void octic_terms(const double *m, double *r, double *ra, double *scr)
{
    double d3[OCT_NTRIP], mono[OCT_NMONO];
    int i;
    for (i = 0; i < OCT_NTRIP; i++)
        d3[i] = m[OCT_TRIP[i][0]] * m[OCT_TRIP[i][1]] * m[OCT_TRIP[i][2]];
    for (i = 0; i < OCT_NMONO; i++)
        mono[i] = d3[OCT_PAIR[i][0]] * d3[OCT_PAIR[i][1]];
    for (i = 0; i < 9; i++)
        table_row(mono, OCT_START[i], OCT_START[i + 1], OCT_IDX, OCT_COEF,
                  OCT_SLOTS, scr, scr + OCT_SLOTS, &r[i], &ra[i]);
}

/* certify.octic_gradient for one case: G, G+ (90 = 9 x 10); G NULL: G+ only */
static void octic_gradient(const double *m, double *G, double *Gp, double *scr)
{
    double d3[GR_NTRIP], d2[GR_NDUO], mono[GR_NMONO];
    int i;
    for (i = 0; i < GR_NTRIP; i++)
        d3[i] = m[GR_TRIP[i][0]] * m[GR_TRIP[i][1]] * m[GR_TRIP[i][2]];
    for (i = 0; i < GR_NDUO; i++)
        d2[i] = m[GR_DUO[i][0]] * m[GR_DUO[i][1]];
    for (i = 0; i < GR_NMONO; i++)
        mono[i] = d3[GR_PAIR[i][0]] * d2[GR_PAIR[i][1]];
    for (i = 0; i < 90; i++)
        table_row(mono, GR_START[i], GR_START[i + 1], GR_IDX, GR_COEF, GR_SLOTS,
                  scr, scr + GR_SLOTS, G ? &G[i] : NULL, &Gp[i]);
}

static const int PAIR_A[10] = {0, 0, 0, 0, 1, 1, 1, 2, 2, 3};
static const int PAIR_B[10] = {0, 1, 2, 3, 1, 2, 3, 2, 3, 3};

static int ceil_log2(Py_ssize_t n) /* math.ceil(math.log2(n)), n >= 1 */
{
    int k = 0;
    while (((Py_ssize_t)1 << k) < n)
        k++;
    return k;
}

typedef struct {
    Py_ssize_t n, blk;
    double *p1, *p2, *W, *e1, *c1, *e2, *c2, *J1, *J2, *q, *dW, *tmp;
    double *g1, *g2, *g1p, *g2p, *hq; /* 9 x blk each */
    double *scr;
} Scratch;

static void scratch_free(Scratch *s)
{
    free(s->p1);
    free(s->g1);
    free(s->scr);
    memset(s, 0, sizeof *s);
}

static int scratch_init(Scratch *s, Py_ssize_t n)
{
    Py_ssize_t blk = n < POINTS ? n : POINTS;
    memset(s, 0, sizeof *s);
    s->n = n;
    s->blk = blk;
    /* p1 p2 W4 e1 c1_4 e2 c2 J1_4 J2_4 q4 dW4 tmp */
    s->p1 = malloc(sizeof(double) * (size_t)n * 31);
    s->g1 = malloc(sizeof(double) * (size_t)blk * 45);
    s->scr = malloc(sizeof(double) * 4 * (GR_SLOTS > OCT_SLOTS ? GR_SLOTS : OCT_SLOTS));
    if (!s->p1 || !s->g1 || !s->scr) {
        scratch_free(s);
        return 0;
    }
    s->p2 = s->p1 + n;
    s->W = s->p2 + n;
    s->e1 = s->W + 4 * n;
    s->c1 = s->e1 + n;
    s->e2 = s->c1 + 4 * n;
    s->c2 = s->e2 + n;
    s->J1 = s->c2 + n;
    s->J2 = s->J1 + 4 * n;
    s->q = s->J2 + 4 * n;
    s->dW = s->q + 4 * n;
    s->tmp = s->dW + 4 * n; /* 2 n */
    s->g2 = s->g1 + 9 * blk;
    s->g1p = s->g2 + 9 * blk;
    s->g2p = s->g1p + 9 * blk;
    s->hq = s->g2p + 9 * blk;
    return 1;
}

/* engine/data.py: phi_float, data_float and data_errors of one case */
static void stage_data(double rho, double lo, double hi, Scratch *s)
{
    const Py_ssize_t n = s->n;
    const double u = U_, rad = 1.0 * RAD_;
    double div = (double)(n - 1), delta = hi - lo, step = delta / div;
    double b = step == 0 ? 2.0 : 1.0, dif = fabs(hi - lo);
    double g2 = 2 * u / (1 - 2 * u);
    Py_ssize_t i;
    int j;
    for (i = 0; i < n; i++) {
        double deg, t, inner, p1, p2, e1, e1f, cos1, sin1, vw[2], v, w, h2, dv,
            dw, sl[2], sv, drho, eps_s, c2, e2, e2f, s_up, curv, rest, X,
            parts[24], c1[4];
        if (step == 0)
            deg = ((double)i / div) * delta;
        else
            deg = (double)i * step;
        deg = deg + lo;
        if (i == n - 1)
            deg = hi;
        p1 = deg * RAD_;
        p2 = phi2_of(p1, rho);
        s->p1[i] = p1;
        s->p2[i] = p2;
        {
            double Wd[4];
            data4(p1, p2, Wd);
            for (j = 0; j < 4; j++)
                s->W[j * n + i] = Wd[j];
        }
        t = (double)i / div;
        inner = (i == 0 || i == n - 1) ? 0.0 : 1.0;
        c1[0] = rad * (1 - t) * lo;
        c1[1] = rad * t * hi;
        c1[2] = rad * t * inner * (hi - lo);
        c1[3] = p1;
        for (j = 0; j < 4; j++)
            s->c1[j * n + i] = c1[j];
        e1 = (u * (rad * b * t * dif + fabs(p1)) * inner + u * fabs(p1)) * 1.001
            + 8 * u * u * (((fabs(c1[0]) + fabs(c1[1])) + fabs(c1[2])) + fabs(c1[3]))
            + TINY;
        e1f = e1 + ((((0.0 + COMMON1_0 * fabs(c1[0])) + COMMON1_1 * fabs(c1[1]))
                     + COMMON1_2 * fabs(c1[2])) + COMMON1_3 * fabs(c1[3]));
        cos1 = cos(p1);
        sin1 = sin(p1);
        dir2(cos1, sin1, rho, vw);
        v = vw[0];
        w = vw[1];
        h2 = v * v + w * w;
        dv = 2 * u * fabs(sin1) + TINY;
        dw = 2 * u * fabs(cos1) + 3.01 * u * rho * fabs(sin1) + u * fabs(w) + TINY;
        slope2(v, w, sl);
        sv = sl[0];
        drho = sl[1];
        eps_s = 2.02 * (fabs(v) * dv + fabs(w) * dw) / h2 + 5 * u;
        c2 = drho * rho;
        e2 = 1.01 * (fabs(w) * dv + fabs(v) * dw) / h2 + 2 * u * fabs(p2)
            + COMMON2 * (eps_s + 8 * u) * fabs(c2) + TINY;
        e2f = e2 + COMMON2 * fabs(c2);
        s_up = sv * (1 + 2 * eps_s);
        curv = 4 * (2 * rho + rho * rho) * s_up * s_up;
        X = e1f + s_up * e1f + e2f;
        rest = 0.5 * S2 * (X * X);
        bound24(p1, p2, parts);
        s->e1[i] = e1;
        s->e2[i] = e2;
        s->c2[i] = c2;
        for (j = 0; j < 4; j++) {
            double d1 = parts[6 * j], d2 = parts[6 * j + 1], ej = parts[6 * j + 2];
            double err_d1 = 1.01 * parts[6 * j + 3] + TINY;
            double err_d2 = 1.01 * parts[6 * j + 4] + TINY, h2_ = parts[6 * j + 5];
            double J1 = d1 + sv * d2, J2 = d2, err1, evaluation, second, q;
            err1 = err_d1 + s_up * err_d2 + eps_s * s_up * h2_ * 1.01
                + g2 * 1.01 * (fabs(d1) + s_up * h2_);
            evaluation = 1.01 * ej + 4 * TINY;
            second = fabs(d2) * (1 + eps_s) * 0.5 * curv * e1f * e1f + rest;
            q = (evaluation + err1 * e1f + err_d2 * e2f + second) * (1 + 0x1p-10);
            s->J1[j * n + i] = J1;
            s->J2[j * n + i] = J2;
            s->q[j * n + i] = q;
            s->dW[j * n + i] = (fabs(J1) * e1f + fabs(J2) * e2f + q) * (1 + 4 * u);
        }
    }
}

static void split(double a, double *hi, double *lo)
{
    double t = 134217729.0 * a;
    *hi = t - (t - a);
    *lo = a - *hi;
}

/* engine/moments.py compensated_sums and data.py data_rounding_bound */
static void stage_moments(Scratch *s, double *M, double *Mlo, double *sigma,
                          double *box)
{
    const Py_ssize_t n = s->n;
    const double u = U_;
    double *a = s->tmp, *c = s->tmp + n;
    int depth = ceil_log2(n) < 1 ? 1 : ceil_log2(n), m, d = 0;
    double gam, g;
    Py_ssize_t i;
    depth += 1;
    gam = depth * u / (1 - depth * u);
    for (m = 0; m < 10; m++) {
        const double *Wa = s->W + PAIR_A[m] * n, *Wb = s->W + PAIR_B[m] * n;
        const double *dWa = s->dW + PAIR_A[m] * n, *dWb = s->dW + PAIR_B[m] * n;
        Py_ssize_t len = n;
        double absum, dsum, sm;
        for (i = 0; i < n; i++) {
            double p = Wa[i] * Wb[i], ah, al, bh, bl;
            split(Wa[i], &ah, &al);
            split(Wb[i], &bh, &bl);
            a[i] = p;
            c[i] = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
        }
        d = 0;
        while (len > 1) {
            Py_ssize_t k, h = len / 2;
            for (k = 0; k < h; k++) {
                double x = a[2 * k], y = a[2 * k + 1], sum = x + y, bb = sum - x;
                double e = (x - (sum - bb)) + (y - bb);
                a[k] = sum;
                c[k] = c[2 * k] + c[2 * k + 1] + e;
            }
            if (len % 2) {
                double x = a[len - 1], y = 0.0, sum = x + y, bb = sum - x;
                double e = (x - (sum - bb)) + (y - bb);
                a[h] = sum;
                c[h] = c[len - 1] + 0.0 + e;
                h++;
            }
            len = h;
            d++;
        }
        M[m] = a[0];
        Mlo[m] = c[0];
        for (i = 0; i < n; i++)
            a[i] = fabs(Wa[i]) * fabs(Wb[i]);
        absum = pw(a, n) * (1 + 2 * gam) + (double)n * TINY;
        for (i = 0; i < n; i++)
            a[i] = fabs(Wa[i]) * dWb[i] + fabs(Wb[i]) * dWa[i] + dWa[i] * dWb[i];
        dsum = pw(a, n);
        sm = gam * absum;
        box[m] = (dsum + sm) * (1 + 2 * gam);
        sigma[m] = absum; /* the absolute sum, for sigma below */
    }
    g = (2 * d + 1) * u / (1 - (2 * d + 1) * u);
    for (m = 0; m < 10; m++)
        sigma[m] = (g * (d + 2) * u * 1.01) * sigma[m] + (double)n * 0x1p-1068;
}

static int floor_div2(int e) { return e >= 0 ? e / 2 : -((-e + 1) / 2); }

static double nanmax0(double v) { return v != v ? v : (v > 0.0 ? v : 0.0); }

/* engine/octic.py data_term: the data's effect on the scaled octic (9) */
static void data_term(Scratch *s, const double *Ms, int e, const double *Mlo,
                      const double *Msig, const double *Mbox, double *out)
{
    const Py_ssize_t n = s->n, B = s->blk;
    const double u = U_;
    /* St[a][b][k]: _sym's S_k[a, b], k last (see the loop over points) */
    double G[90], Gp[90], Gu[90], St[4][4][9], Spt[4][4][9], Ml[10], Gl[90];
    double first[9] = {0}, quad[10] = {0}, common[9][5], common_err[9][5];
    double theta[5] = {COMMON1_0, COMMON1_1, COMMON1_2, COMMON1_3, COMMON2};
    double back, sc, gd, up, sigma[10], lo[10], box[10], t[10];
    int f = floor_div2(e), k, m, a, bb, p, blocks, depth;
    Py_ssize_t i0, i;
    double *tmp = s->tmp;
    memset(common, 0, sizeof common);
    memset(common_err, 0, sizeof common_err);
    octic_gradient(Ms, G, Gp, s->scr);
    for (i = 0; i < 90; i++)
        Gu[i] = fabs(G[i]) + GR_GAMMA * Gp[i] * 1.01;
    back = ldexp(1.0, 2 * f - e);
    for (k = 0; k < 9; k++)
        for (m = 0; m < 10; m++) {
            double two = PAIR_A[m] == PAIR_B[m] ? 2 : 1;
            St[PAIR_A[m]][PAIR_B[m]][k] = St[PAIR_B[m]][PAIR_A[m]][k]
                = G[k * 10 + m] * two;
            Spt[PAIR_A[m]][PAIR_B[m]][k] = Spt[PAIR_B[m]][PAIR_A[m]][k]
                = Gp[k * 10 + m] * two;
        }
    blocks = (int)((n + POINTS - 1) / POINTS);
    depth = ceil_log2(B) < 1 ? 1 : ceil_log2(B); /* B = min(n, POINTS) */
    depth += blocks + 2;
    gd = depth * u / (1 - depth * u);
    up = 1 + 2 * gd;
    sc = ldexp(1.0, -f);
    for (i0 = 0; i0 < n; i0 += POINTS) {
        Py_ssize_t P = n - i0 < POINTS ? n - i0 : POINTS;
        for (i = 0; i < P; i++) {
            /* every k at once (the same operations in the same order for
               each k: a loop the compiler may vectorize) */
            double W[4], Wa[4], J1[4], J2[4], q[4];
            double g1[9], g2[9], g1p[9], g2p[9], hq[9];
            for (a = 0; a < 4; a++) {
                W[a] = s->W[a * n + i0 + i] * sc;
                Wa[a] = fabs(W[a]);
                J1[a] = s->J1[a * n + i0 + i] * sc;
                J2[a] = s->J2[a * n + i0 + i] * sc;
                q[a] = s->q[a * n + i0 + i] * sc;
            }
            for (k = 0; k < 9; k++)
                g1[k] = g2[k] = g1p[k] = g2p[k] = hq[k] = 0.0;
            for (a = 0; a < 4; a++) {
                double h[9], hp[9], aj1 = fabs(J1[a]), aj2 = fabs(J2[a]);
                for (k = 0; k < 9; k++) {
                    h[k] = 0.0 + St[a][0][k] * W[0];
                    hp[k] = 0.0 + Spt[a][0][k] * Wa[0];
                }
                for (bb = 1; bb < 4; bb++)
                    for (k = 0; k < 9; k++) {
                        h[k] = h[k] + St[a][bb][k] * W[bb];
                        hp[k] = hp[k] + Spt[a][bb][k] * Wa[bb];
                    }
                for (k = 0; k < 9; k++) {
                    g1[k] = g1[k] + h[k] * J1[a];
                    g2[k] = g2[k] + h[k] * J2[a];
                    g1p[k] = g1p[k] + hp[k] * aj1;
                    g2p[k] = g2p[k] + hp[k] * aj2;
                    hq[k] = hq[k] + (fabs(h[k]) + GR_GTOT * hp[k]) * q[a];
                }
            }
            for (k = 0; k < 9; k++) {
                s->g1[k * B + i] = g1[k];
                s->g2[k * B + i] = g2[k];
                s->g1p[k * B + i] = g1p[k];
                s->g2p[k * B + i] = g2p[k];
                s->hq[k * B + i] = hq[k];
            }
        }
        for (k = 0; k < 9; k++) {
            const double *g1 = s->g1 + k * B, *g2 = s->g2 + k * B;
            const double *g1p = s->g1p + k * B, *g2p = s->g2p + k * B;
            const double *hq = s->hq + k * B;
            for (i = 0; i < P; i++)
                tmp[i] = (fabs(g1[i]) + GR_GTOT * g1p[i]) * s->e1[i0 + i]
                    + (fabs(g2[i]) + GR_GTOT * g2p[i]) * s->e2[i0 + i] + hq[i];
            first[k] += pw(tmp, P) * up;
            for (p = 0; p < 5; p++) {
                const double *cp = p < 4 ? s->c1 + p * n + i0 : s->c2 + i0;
                const double *gp = p < 4 ? g1 : g2, *app = p < 4 ? g1p : g2p;
                for (i = 0; i < P; i++)
                    tmp[i] = gp[i] * cp[i];
                common[k][p] += pw(tmp, P);
                for (i = 0; i < P; i++)
                    tmp[i] = (gd * fabs(gp[i]) + GR_GTOT * app[i]) * fabs(cp[i]);
                common_err[k][p] += pw(tmp, P) * up;
            }
        }
        for (m = 0; m < 10; m++) {
            const double *da = s->dW + PAIR_A[m] * n + i0;
            const double *db = s->dW + PAIR_B[m] * n + i0;
            for (i = 0; i < P; i++)
                tmp[i] = (da[i] * sc) * (db[i] * sc);
            quad[m] += pw(tmp, P) * up;
        }
    }
    for (m = 0; m < 10; m++) {
        sigma[m] = ldexp(Msig[m], -e);
        lo[m] = ldexp(Mlo[m], -e);
        box[m] = ldexp(Mbox[m], -e);
        Ml[m] = fabs(Ms[m]) + LIFT * box[m];
    }
    octic_gradient(Ml, NULL, Gl, s->scr);
    for (k = 0; k < 9; k++) {
        double known, second, R2;
        for (p = 0; p < 5; p++)
            t[p] = (fabs(common[k][p]) + common_err[k][p]) * up * theta[p];
        first[k] += pw(t, 5) * up;
        for (m = 0; m < 10; m++)
            t[m] = G[k * 10 + m] * lo[m];
        known = fabs(pw(t, 10));
        for (m = 0; m < 10; m++)
            t[m] = (gd * fabs(G[k * 10 + m]) + GR_GTOT * Gp[k * 10 + m]) * fabs(lo[m]);
        known = known + pw(t, 10);
        for (m = 0; m < 10; m++)
            t[m] = Gu[k * 10 + m] * (quad[m] * back + sigma[m]);
        second = pw(t, 10) * up;
        for (m = 0; m < 10; m++) {
            double dG = (Gl[k * 10 + m] * (1 + GR_GAMMA)
                         - Gp[k * 10 + m] * (1 - GR_GAMMA)) / (LIFT * (1 - 4 * u));
            t[m] = nanmax0(dG) * box[m];
        }
        R2 = pw(t, 10) * up;
        out[k] = (first[k] * back + known * up + second + R2) * up
            + (double)n * 0x1p-1000;
    }
}

/* certify.octic_with_bound with the data term, one case */
static void stage_octic(Scratch *s, const double *M, const double *Mlo,
                        const double *Msig, const double *Mbox, double *r,
                        double *err, double *shift)
{
    double big = 0.0, Ms[10], ro[9], ra[9], sh[9];
    int e = 0, m, k, isnan_ = 0;
    for (m = 0; m < 10; m++) {
        double a = fabs(M[m]);
        if (a != a)
            isnan_ = 1;
        else if (a > big)
            big = a;
    }
    if (!isnan_ && big > 0 && isfinite(big))
        frexp(big, &e);
    for (m = 0; m < 10; m++)
        Ms[m] = ldexp(M[m], -e);
    octic_terms(Ms, ro, ra, s->scr);
    data_term(s, Ms, e, Mlo, Msig, Mbox, sh);
    for (k = 0; k < 9; k++) {
        double rounding = 3 * OCT_GAMMA * ra[k] + 0x1p-1000 * OCT_ABSCOEF[k];
        r[k] = ldexp(ro[k], 6 * e);
        err[k] = ldexp(rounding, 6 * e) + ldexp(sh[k], 6 * e);
        shift[k] = ldexp(sh[k], 6 * e);
    }
}

/* ---- x, polish, kind, z: engine/xcubic.py, polish.py, kind.py ---- */

/* the real parts of the roots of p0 x^3 + p1 x^2 + p2 x + p3 (NaN padded):
   Cardano's values refined by Newton in complex arithmetic (numpy takes
   the companion matrix's eigenvalues; the candidates are polished next) */
typedef struct { double re, im; } cplx;

static cplx cmul(cplx a, cplx b)
{
    cplx r = {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
    return r;
}
static cplx cdiv(cplx a, cplx b)
{
    double s = fabs(b.re) > fabs(b.im) ? fabs(b.re) : fabs(b.im);
    cplx r;
    if (!(s > 0)) {
        r.re = r.im = NAN;
        return r;
    }
    {
        double br = b.re / s, bi = b.im / s, d = br * br + bi * bi;
        r.re = ((a.re / s) * br + (a.im / s) * bi) / d;
        r.im = ((a.im / s) * br - (a.re / s) * bi) / d;
    }
    return r;
}

static void cubic_polish(const double *c, int deg, cplx *z)
{
    int it;
    for (it = 0; it < 4; it++) {
        cplx v = {c[0], 0.0}, dv = {0.0, 0.0}, step, nz;
        double before, after;
        int k;
        for (k = 1; k <= deg; k++) {
            dv = cmul(dv, *z);
            dv.re += v.re;
            dv.im += v.im;
            v = cmul(v, *z);
            v.re += c[k];
        }
        before = hypot(v.re, v.im);
        if (!(before > 0))
            return;
        step = cdiv(v, dv);
        nz.re = z->re - step.re;
        nz.im = z->im - step.im;
        {
            cplx w = {c[0], 0.0};
            for (k = 1; k <= deg; k++) {
                w = cmul(w, nz);
                w.re += c[k];
            }
            after = hypot(w.re, w.im);
        }
        if (!(after < before))
            return;
        *z = nz;
    }
}

static void x_roots(const double *p, double *xr)
{
    int lead = 0, deg;
    xr[0] = xr[1] = xr[2] = NAN;
    while (lead < 4 && p[lead] == 0)
        lead++;
    deg = 3 - lead;
    if (lead > 0 && (lead == 4 || p[lead] != p[lead]))
        return;
    if (deg == 3) {
        double a = p[1] / p[0], b = p[2] / p[0], cc = p[3] / p[0];
        double pp = b - a * a / 3.0, qq = 2.0 * a * a * a / 27.0 - a * b / 3.0 + cc;
        double D = (qq / 2.0) * (qq / 2.0) + (pp / 3.0) * (pp / 3.0) * (pp / 3.0);
        double mon[4] = {1.0, a, b, cc};
        cplx z[3];
        int k;
        if (D > 0) {
            double A = -copysign(cbrt(fabs(qq) / 2.0 + sqrt(D)), qq);
            double Bv = A != 0 ? -pp / (3.0 * A) : 0.0;
            z[0].re = A + Bv - a / 3.0;
            z[0].im = 0.0;
            z[1].re = -(A + Bv) / 2.0 - a / 3.0;
            z[1].im = sqrt(3.0) / 2.0 * (A - Bv);
            z[2] = z[1];
            z[2].im = -z[1].im;
        } else {
            double r = sqrt(-pp / 3.0), arg = r > 0 ? -qq / (2.0 * r * r * r) : 0.0, ph;
            arg = arg < -1.0 ? -1.0 : (arg > 1.0 ? 1.0 : arg);
            ph = acos(arg);
            for (k = 0; k < 3; k++) {
                z[k].re = 2.0 * r * cos((ph + 2.0 * 3.141592653589793 * k) / 3.0)
                    - a / 3.0;
                z[k].im = 0.0;
            }
        }
        for (k = 0; k < 3; k++) {
            if (z[k].im != 0 && k == 2) { /* the conjugate of the polished pair */
                z[2] = z[1];
                z[2].im = -z[1].im;
                break;
            }
            cubic_polish(mon, 3, &z[k]);
        }
        for (k = 0; k < 3; k++)
            xr[k] = z[k].re;
    } else if (deg == 2) {
        double a = p[lead + 1] / p[lead], b = p[lead + 2] / p[lead];
        double D = a * a / 4.0 - b;
        if (D >= 0) {
            double s = -a / 2.0 - copysign(sqrt(D), a);
            xr[0] = s;
            xr[1] = s != 0 ? b / s : 0.0;
        } else {
            xr[0] = xr[1] = -a / 2.0;
        }
    } else if (deg == 1) {
        xr[0] = -p[3] / p[2];
    }
}

static double maxabs10(const double *M) /* np.max(np.abs(M)): NaN propagates */
{
    double big = fabs(M[0]);
    int m;
    for (m = 1; m < 10; m++) {
        double a = fabs(M[m]);
        if (a != a || big != big)
            big = NAN;
        else if (a > big)
            big = a;
    }
    return big;
}

/* numpy's maximum and minimum: NaN propagates */
static double nmax(double a, double b)
{
    return (a != a || b != b) ? NAN : (a > b ? a : b);
}

static double nmin(double a, double b)
{
    return (a != a || b != b) ? NAN : (a < b ? a : b);
}

typedef struct {
    double x, y, res, z, ev_lo, ev_hi;
    int kind, doubt;
} Pt;

/* Newton on (11) from (x, y): polish.newton for one point */
static void newton_point(const double *M, double *px, double *py, double *res)
{
    double x = *px, y = *py, last = INFINITY, g[2];
    int it;
    for (it = 0; it < NEWTON_ITERS; it++) {
        double o[5], det, dx, dy, size;
        int sing, done;
        newton5(x, y, M, o);
        det = o[2] * o[4] - o[3] * o[3];
        sing = !(det != 0) || !isfinite(det);
        dx = sing ? 0.0 : (-o[0] * o[4] + o[1] * o[3]) / det;
        dy = sing ? 0.0 : (o[0] * o[3] - o[1] * o[2]) / det;
        x = x + dx;
        y = y + dy;
        size = nmax(fabs(dx) / (1 + fabs(x)), fabs(dy) / (1 + fabs(y)));
        done = sing || size <= 4e-16 || (size < 1e-9 && size > 0.5 * last);
        last = size;
        if (done)
            break;
    }
    grad2(x, y, M, g);
    *px = x;
    *py = y;
    *res = nmax(fabs(g[0]), fabs(g[1]));
}

static int same_point(double xa, double ya, double xb, double yb, double tol)
{
    return fabs(xa - xb) <= tol * (1 + fabs(xb))
        && fabs(ya - yb) <= tol * (1 + fabs(yb));
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    if (x != x)
        return y != y ? 0 : 1; /* NaN last, as numpy sorts */
    if (y != y)
        return -1;
    return x < y ? -1 : (x > y ? 1 : 0);
}

/* one case: the points (at most 24) from its proven roots ys (8, +inf
   padded, ascending), the distinct y among them and the escalation bits
   RESIDUAL (2), COUNT (4), KIND (8), CONDITION (16) of engine/core.py */
static int back_case(const double *M, const double *box, const double *ys,
                     int n_real, int proven, const double *W, Py_ssize_t n,
                     double rel_tol, double point_tol, double *tmp, Pt *out,
                     int *n_dist, int *flags)
{
    double cx[24], cy[24], tol = SAME_POINT, big, sy[24];
    int nc = 0, j, k, np_ = 0, nd = 0;
    *flags = 0;
    for (j = 0; j < 7; j++) {
        double a = ys[j], b = ys[j + 1], gap;
        gap = fabs(b - a) / (1 + nmax(fabs(b), fabs(a)));
        gap = isfinite(gap) ? gap / 4 : SAME_POINT;
        tol = nmin(tol, gap);
    }
    tol = nmin(SAME_POINT, tol);
    for (j = 0; j < 8; j++) {
        double c8[8], xr[3], rel[3], best = INFINITY;
        if (!isfinite(ys[j]))
            continue;
        cubics8(ys[j], M, c8);
        x_roots(c8, xr);
        for (k = 0; k < 3; k++) {
            double x = xr[k], q = c8[4], qv, qs;
            double pw3 = pow(x, 3.0), ax = fabs(x);
            qv = fabs((((0.0 + q * pw3) + c8[5] * (x * x)) + c8[6] * x) + c8[7] * 1.0);
            qs = (((0.0 + fabs(c8[4]) * pow(ax, 3.0)) + fabs(c8[5]) * (ax * ax))
                  + fabs(c8[6]) * ax) + fabs(c8[7]) * 1.0;
            rel[k] = qs > 0 ? qv / qs : qv;
            if (isfinite(rel[k]) && rel[k] < best)
                best = rel[k];
        }
        for (k = 0; k < 3; k++)
            if (isfinite(xr[k])
                && (rel[k] <= X_KEEP_REL * best || rel[k] <= X_KEEP_ABS)) {
                cx[nc] = xr[k];
                cy[nc] = ys[j];
                nc++;
            }
    }
    big = maxabs10(M);
    for (j = 0; j < nc; j++) {
        double x = cx[j], y = cy[j], res;
        int dup = 0;
        newton_point(M, &x, &y, &res);
        if (fabs(x) < ORIGIN && fabs(y) < ORIGIN)
            continue;
        for (k = 0; k < np_ && !dup; k++)
            dup = same_point(x, y, out[k].x, out[k].y, tol);
        if (dup)
            continue;
        out[np_].x = x;
        out[np_].y = y;
        out[np_].res = res;
        np_++;
    }
    for (j = 0; j < np_; j++) {
        Pt *p = &out[j];
        double h[3], mid, rad, lo, hi, bg, ratio, size, scale, rel, c4[4];
        Py_ssize_t i;
        hess3(p->x, p->y, M, h);
        mid = 0.5 * (h[0] + h[2]);
        rad = hypot(0.5 * (h[0] - h[2]), h[1]);
        lo = mid - rad;
        hi = mid + rad;
        bg = nmax(fabs(lo), fabs(hi));
        ratio = bg > 0 ? nmin(fabs(lo), fabs(hi)) / bg : 0.0;
        p->kind = lo > 0 ? 0 : (hi < 0 ? 2 : 1);
        if (ratio <= DEGENERATE)
            p->kind = 3;
        p->ev_lo = lo;
        p->ev_hi = hi;
        size = big * ((1 + fabs(p->x) + fabs(p->y)) * (1 + fabs(p->x) + fabs(p->y)));
        p->doubt = nmin(fabs(mid - rad), fabs(mid + rad)) < KIND_DOUBT * size;
        if (p->doubt)
            *flags |= 8;
        scale = big * pow(1 + fabs(p->x) + fabs(p->y), 3.0);
        rel = scale > 0 ? p->res / scale : p->res;
        if (!(rel <= rel_tol))
            *flags |= 2;
        { /* kind.forward_error */
            double unit[10] = {0}, g[2], sx = 0.0, sy = 0.0, fe;
            int m;
            for (m = 0; m < 10; m++) {
                unit[m] = 1.0;
                grad2(p->x, p->y, unit, g);
                unit[m] = 0.0;
                sx = sx + fabs(g[0]) * fabs(M[m]);
                sy = sy + fabs(g[1]) * fabs(M[m]);
            }
            fe = 0x1p-52 * nmax(sx, sy)
                / (nmin(fabs(lo), fabs(hi)) * nmax(fabs(p->x), fabs(p->y)));
            if (!(fe <= point_tol))
                *flags |= 16;
        }
        fc4(p->x, p->y, c4);
        for (i = 0; i < n; i++) {
            double f = c4[0] * W[i] + c4[1] * W[n + i] + c4[2] * W[2 * n + i]
                + c4[3] * W[3 * n + i];
            tmp[i] = f * f;
        }
        p->z = 0.5 * pw(tmp, n);
        sy[j] = p->y;
    }
    qsort(sy, (size_t)np_, sizeof(double), cmp_double);
    for (j = 0; j < np_; j++)
        if (j == 0 || fabs(sy[j] - sy[j - 1]) > tol * (1 + fabs(sy[j])))
            nd++;
    *n_dist = nd;
    if (proven && nd != n_real)
        *flags |= 4;
    return np_;
}

/* ---- the octic's roots and inclusion discs: certify.disc_roots ---- */

static cplx cadd(cplx a, cplx b) { cplx r = {a.re + b.re, a.im + b.im}; return r; }
static cplx csub(cplx a, cplx b) { cplx r = {a.re - b.re, a.im - b.im}; return r; }
static double cabs_(cplx a) { return hypot(a.re, a.im); }

/* Bini's start: circles whose radii are the slopes of the upper convex hull
   of (power, log |a_k|) of the monic a (degree 8); 0 for a zero tail */
static int bini_start(const double *a, cplx *z)
{
    double px[9], py[9];
    int hx[9], nh = 0, np_ = 0, k, i, m = 0, zeros = 0;
    for (k = 8; k >= 0 && a[k] == 0; k--)
        zeros++;
    for (i = 0; i < zeros; i++) {
        z[m].re = z[m].im = 0.0;
        m++;
    }
    for (k = 8 - zeros; k >= 0; k--) {
        if (a[k] == 0)
            continue;
        px[np_] = (double)(8 - k);
        py[np_] = log(fabs(a[k]));
        np_++;
    }
    for (i = 0; i < np_; i++) {
        while (nh >= 2) {
            int p0 = hx[nh - 2], p1 = hx[nh - 1];
            double cross = (px[p1] - px[p0]) * (py[i] - py[p0])
                - (py[p1] - py[p0]) * (px[i] - px[p0]);
            if (cross >= 0)
                nh--;
            else
                break;
        }
        hx[nh++] = i;
    }
    for (i = 0; i + 1 < nh; i++) {
        int p0 = hx[i], p1 = hx[i + 1], cnt = (int)(px[p1] - px[p0]);
        double rad = exp((py[p0] - py[p1]) / (px[p1] - px[p0]));
        for (k = 0; k < cnt && m < 8; k++) {
            double ang = 3.141592653589793 * (2.0 * k + 0.4) / cnt + 0.7 * i;
            z[m].re = rad * cos(ang);
            z[m].im = rad * sin(ang);
            m++;
        }
    }
    return m == 8;
}

/* Aberth-Ehrlich on the monic octic a (a[0] = 1), Gauss-Seidel sweeps; a
   centre stops once its value is within the evaluation's rounding */
static int aberth(const double *a, cplx *z)
{
    int it, i, j, k, done[8] = {0}, left = 8;
    if (!bini_start(a, z))
        return 0;
    for (it = 0; it < 100 && left > 0; it++) {
        for (i = 0; i < 8; i++) {
            cplx v = {a[0], 0.0}, dv = {0.0, 0.0}, ratio, s = {0.0, 0.0}, w, den;
            double az = sqrt(z[i].re * z[i].re + z[i].im * z[i].im), h = fabs(a[0]);
            if (done[i])
                continue;
            for (k = 1; k <= 8; k++) {
                dv = cadd(cmul(dv, z[i]), v);
                v = cmul(v, z[i]);
                v.re += a[k];
                h = h * az + fabs(a[k]);
            }
            if (v.re * v.re + v.im * v.im <= (32 * U_ * h) * (32 * U_ * h)) {
                done[i] = 1;
                left--;
                continue;
            }
            ratio = cdiv(v, dv);
            for (j = 0; j < 8; j++) { /* s += 1 / (z_i - z_j) */
                double dr = z[i].re - z[j].re, di = z[i].im - z[j].im;
                double q = dr * dr + di * di;
                if (j == i || !(q > 0))
                    continue;
                s.re += dr / q;
                s.im -= di / q;
            }
            den.re = 1.0 - (ratio.re * s.re - ratio.im * s.im);
            den.im = -(ratio.re * s.im + ratio.im * s.re);
            w = cdiv(ratio, den);
            if (!isfinite(w.re) || !isfinite(w.im))
                return 0;
            z[i] = csub(z[i], w);
            if (fabs(w.re) + fabs(w.im) <= 1e-16 * (1 + az)) {
                done[i] = 1;
                left--;
            }
        }
    }
    return 1; /* the discs decide whether these centres prove anything */
}

/* disc_roots for one case: r, err (9), highest first. Writes y, rad (8,
   ascending real roots, +inf padded) and returns proven (1), with n_real,
   n_complex; 0 when these centres prove nothing (the caller's tiers) */
static int discs_case(const double *r, const double *err, double *y, double *rad,
                      int *n_real, int *n_cx)
{
    const double u = U_;
    double scale = 0.0, rn[9], en[9], a[9], az[8], pz[8], habs[8], ebox[8],
        radius[8], d[8][8], ys[8], rs[8];
    cplx z[8];
    int k, i, j, snap[8], nr = 0, isn = 0;
    for (k = 0; k < 8; k++) {
        y[k] = INFINITY;
        rad[k] = INFINITY;
    }
    *n_real = 0;
    *n_cx = 0;
    for (k = 0; k < 9; k++) {
        double v = fabs(r[k]);
        if (v != v)
            isn = 1;
        else if (v > scale)
            scale = v;
        if (!isfinite(err[k]))
            return 0;
    }
    if (isn || !isfinite(scale) || !(scale > 0) || !(fabs(r[0]) > 2 * err[0]))
        return 0;
    for (k = 0; k < 9; k++) {
        rn[k] = r[k] / scale;
        en[k] = err[k] / scale;
    }
    for (k = 0; k < 9; k++)
        a[k] = rn[k] / rn[0];
    a[0] = 1.0;
    if (!aberth(a, z))
        return 0;
    /* conjugate pairs exactly: each upper centre's partner is its mirror */
    for (i = 0; i < 8; i++) {
        snap[i] = fabs(z[i].im) <= SNAP * (1 + cabs_(z[i]));
        if (snap[i])
            z[i].im = 0.0;
    }
    for (i = 0; i < 8; i++) {
        int best = -1;
        double bd = INFINITY;
        if (snap[i] || z[i].im <= 0)
            continue;
        for (j = 0; j < 8; j++) {
            cplx m = {z[i].re, -z[i].im};
            double dd;
            if (j == i || snap[j] || z[j].im >= 0)
                continue;
            dd = cabs_(csub(z[j], m));
            if (dd < bd) {
                bd = dd;
                best = j;
            }
        }
        if (best < 0)
            return 0;
        z[best].re = z[i].re;
        z[best].im = -z[i].im;
        snap[best] = 2; /* paired */
    }
    for (i = 0; i < 8; i++)
        if (snap[i] == 2)
            snap[i] = 0;
    for (i = 0; i < 8; i++) {
        cplx v = {0.0, 0.0};
        double h = 0.0, eb = 0.0;
        az[i] = cabs_(z[i]);
        for (k = 0; k < 9; k++) {
            v = cmul(v, z[i]);
            v.re += rn[k];
            h = h * az[i] + fabs(rn[k]);
            eb = eb * az[i] + en[k];
        }
        pz[i] = cabs_(v);
        habs[i] = h;
        ebox[i] = eb;
    }
    for (i = 0; i < 8; i++) {
        double den = fabs(rn[0]) - en[0], prod = 1.0, w;
        for (j = 0; j < 8; j++) {
            d[i][j] = i == j ? 1.0 : cabs_(csub(z[i], z[j]));
            prod = prod * d[i][j];
        }
        den = den * prod;
        w = (pz[i] + 40 * u / (1 - 40 * u) * habs[i] + ebox[i]) / (den * (1 - 32 * u));
        radius[i] = 8 * w * (1 + 1e-12);
        if (!isfinite(radius[i]))
            return 0;
    }
    for (i = 0; i < 8; i++)
        for (j = 0; j < 8; j++)
            if (i != j && !(d[i][j] * (1 - 4 * u) > radius[i] + radius[j]))
                return 0;
    for (i = 0; i < 8; i++)
        if (snap[i]) {
            ys[nr] = z[i].re;
            rs[nr] = radius[i];
            nr++;
        }
    for (i = 1; i < nr; i++) { /* ascending */
        double a1 = ys[i], b1 = rs[i];
        j = i - 1;
        while (j >= 0 && ys[j] > a1) {
            ys[j + 1] = ys[j];
            rs[j + 1] = rs[j];
            j--;
        }
        ys[j + 1] = a1;
        rs[j + 1] = b1;
    }
    for (i = 0; i < nr; i++) {
        y[i] = ys[i];
        rad[i] = rs[i];
    }
    *n_real = nr;
    *n_cx = 8 - nr;
    return 1;
}

/* ------------------------------------------------------------------------ */
/* Python interface: contiguous buffers in and out, the GIL released around
   the loop (no Python object is touched inside it) */

static int grab(PyObject *o, Py_buffer *b, int writable, Py_ssize_t want,
                const char *name)
{
    int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(o, b, flags) < 0)
        return 0;
    if (b->itemsize != 8 || !b->format || b->format[0] != 'd' || b->format[1] != '\0'
        || b->len / 8 != want) {
        PyErr_Format(PyExc_ValueError, "%s: expected a contiguous float64 array "
                     "of %zd items", name, want);
        PyBuffer_Release(b);
        return 0;
    }
    return 1;
}

#define N_FRONT 14

static PyObject *py_front(PyObject *self, PyObject *args)
{
    static const char *names[N_FRONT] = {"rho", "lo", "hi", "M", "Mlo", "sigma",
                                         "box", "r", "err", "shift", "W", "y",
                                         "radius", "count"};
    PyObject *obj[N_FRONT];
    Py_buffer buf[N_FRONT];
    Py_ssize_t n, c, i, want[N_FRONT];
    int got = 0, fail = 0;
    (void)self;
    if (!PyArg_ParseTuple(args, "nnOOOOOOOOOOOOOO", &c, &n, &obj[0], &obj[1],
                          &obj[2], &obj[3], &obj[4], &obj[5], &obj[6], &obj[7],
                          &obj[8], &obj[9], &obj[10], &obj[11], &obj[12], &obj[13]))
        return NULL;
    if (n < 3 || c < 0) {
        PyErr_SetString(PyExc_ValueError, "front: n must be >= 3, c >= 0");
        return NULL;
    }
    want[0] = want[1] = want[2] = c;
    want[3] = want[4] = want[5] = want[6] = 10 * c;
    want[7] = want[8] = want[9] = 9 * c;
    want[10] = 4 * n * c;
    want[11] = want[12] = 8 * c;
    want[13] = 3 * c;
    for (got = 0; got < N_FRONT; got++)
        if (!grab(obj[got], &buf[got], got >= 3, want[got], names[got]))
            goto done;
    {
        const double *rho = buf[0].buf, *lo = buf[1].buf, *hi = buf[2].buf;
        double *M = buf[3].buf, *Mlo = buf[4].buf, *sig = buf[5].buf,
               *box = buf[6].buf, *r = buf[7].buf, *err = buf[8].buf,
               *shift = buf[9].buf, *W = buf[10].buf, *y = buf[11].buf,
               *rad = buf[12].buf, *cnt = buf[13].buf;
        Py_BEGIN_ALLOW_THREADS
        Scratch s;
        if (!scratch_init(&s, n)) {
            fail = 1;
        } else {
            for (i = 0; i < c; i++) {
                stage_data(rho[i], lo[i], hi[i], &s);
                stage_moments(&s, M + 10 * i, Mlo + 10 * i, sig + 10 * i,
                              box + 10 * i);
                stage_octic(&s, M + 10 * i, Mlo + 10 * i, sig + 10 * i, box + 10 * i,
                            r + 9 * i, err + 9 * i, shift + 9 * i);
                memcpy(W + 4 * n * i, s.W, sizeof(double) * 4 * (size_t)n);
                {
                    int nr, nc, ok = discs_case(r + 9 * i, err + 9 * i, y + 8 * i,
                                                rad + 8 * i, &nr, &nc);
                    cnt[3 * i] = nr;
                    cnt[3 * i + 1] = nc;
                    cnt[3 * i + 2] = ok;
                }
            }
            scratch_free(&s);
        }
        Py_END_ALLOW_THREADS
    }
    if (fail)
        PyErr_NoMemory();
done:
    for (i = 0; i < got; i++)
        PyBuffer_Release(&buf[i]);
    if (PyErr_Occurred())
        return NULL;
    Py_RETURN_NONE;
}


static PyObject *py_back(PyObject *self, PyObject *args)
{
    static const char *names[8] = {"M", "ys", "n_real", "proven", "W", "points",
                                   "per_case", "box"};
    PyObject *obj[8];
    Py_buffer buf[8];
    Py_ssize_t n, c, i, want[8], count = 0;
    double rel_tol, point_tol;
    int got = 0, fail = 0;
    (void)self;
    if (!PyArg_ParseTuple(args, "nnddOOOOOOOO", &c, &n, &rel_tol, &point_tol,
                          &obj[0], &obj[7], &obj[1], &obj[2], &obj[3], &obj[4],
                          &obj[5], &obj[6]))
        return NULL;
    if (n < 1 || c < 0) {
        PyErr_SetString(PyExc_ValueError, "back: n must be >= 1, c >= 0");
        return NULL;
    }
    want[0] = 10 * c;
    want[1] = 8 * c;
    want[2] = want[3] = c;
    want[4] = 4 * n * c;
    want[5] = 24 * 9 * c;
    want[6] = 2 * c;
    want[7] = 10 * c;
    for (got = 0; got < 8; got++)
        if (!grab(obj[got], &buf[got], got == 5 || got == 6, want[got], names[got]))
            goto done;
    {
        const double *M = buf[0].buf, *ys = buf[1].buf, *nr = buf[2].buf,
                     *pv = buf[3].buf, *W = buf[4].buf, *bx = buf[7].buf;
        double *pts = buf[5].buf, *per = buf[6].buf;
        Py_BEGIN_ALLOW_THREADS
        double *tmp = malloc(sizeof(double) * (size_t)n);
        if (!tmp) {
            fail = 1;
        } else {
            for (i = 0; i < c; i++) {
                Pt out[24];
                int nd, flags, k, np_;
                np_ = back_case(M + 10 * i, bx + 10 * i, ys + 8 * i, (int)nr[i],
                                pv[i] != 0, W + 4 * n * i, n, rel_tol, point_tol,
                                tmp, out, &nd, &flags);
                for (k = 0; k < np_; k++) {
                    double *row = pts + 9 * count;
                    row[0] = (double)i;
                    row[1] = out[k].x;
                    row[2] = out[k].y;
                    row[3] = out[k].res;
                    row[4] = out[k].z;
                    row[5] = (double)out[k].kind;
                    row[6] = out[k].ev_lo;
                    row[7] = out[k].ev_hi;
                    row[8] = (double)out[k].doubt;
                    count++;
                }
                per[2 * i] = (double)nd;
                per[2 * i + 1] = (double)flags;
            }
            free(tmp);
        }
        Py_END_ALLOW_THREADS
    }
    if (fail)
        PyErr_NoMemory();
done:
    for (i = 0; i < got; i++)
        PyBuffer_Release(&buf[i]);
    if (PyErr_Occurred())
        return NULL;
    return PyLong_FromSsize_t(count);
}

static PyMethodDef methods[] = {
    {"front", py_front, METH_VARARGS,
     "front(c, n, rho, lo, hi, M, Mlo, sigma, box, r, err, shift, W, y, radius, "
     "count): per case the data, moments and octic with their rigorous bounds "
     "and the inclusion discs of its real roots (outputs are (c, 10), (c, 9), "
     "(c, 4, n), (c, 8) and count (c, 3) [n_real, n_complex, proven] float64 "
     "arrays, written in place)"},
    {"back", py_back, METH_VARARGS,
     "back(c, n, rel_tol, point_tol, M, box, ys, n_real, proven, W, points, "
     "per_case) -> count: "
     "per case x from the cubics, Newton, the origin dropped, merged points, "
     "kind, z; points (24 c, 9) rows [case, x, y, residual, z, kind, ev_lo, "
     "ev_hi, doubt], per_case (c, 2) [distinct y, escalation bits]"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_cengine",
                                    "The compiled float64 engine stages "
                                    "(generated from kinsym's derivation).", -1,
                                    methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__cengine(void)
{
    PyObject *mod = PyModule_Create(&module);
    if (mod && PyModule_AddStringConstant(mod, "KEY", KEY) < 0) {
        Py_DECREF(mod);
        return NULL;
    }
    return mod;
}
"""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="compare with the committed file instead of writing")
    args = parser.parse_args(argv)
    outputs = ((TARGET, source, key), (ENGINE_TARGET, engine_source, engine_key))
    stale = 0
    for target, make, k in outputs:
        text = make()
        if args.check:
            old = target.read_text() if target.is_file() else ""
            if old != text:
                print(f"{target.name} is not the fresh generation from the "
                      "derivation; run scripts/gen_ckernels.py", file=sys.stderr)
                stale = 1
            continue
        target.write_text(text)
        print(f"wrote {target.relative_to(target.parents[2])} ({k()})")
    return stale


if __name__ == "__main__":
    sys.exit(main())
