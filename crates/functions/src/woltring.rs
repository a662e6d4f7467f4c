//! Woltring's GCVSPL (1986): fitting natural splines of odd degree `2m − 1` by generalized
//! cross-validation, a known error variance or a given smoothing parameter, and evaluating them
//! and their derivatives (SPLDER).
//!
//! This follows the sequence of floating-point operations of the C translation Simbody ships
//! (`SimTKmath/Geometry/src/gcvspl.cpp`, used by `SimTK::SplineFitter` and `SimTK::Spline`), so
//! that the coefficients and values agree with OpenSim's GCVSpline to the last bit or nearly so.
//! Indices in this file are 1-based like the original Fortran; band matrices are stored column by
//! column with the band offset as the row index.
//!
//! The spline minimises `Σ (y_i − s(x_i))² / n + p · ∫ (s^(m))² dx` over natural splines; the
//! coefficients returned are the `n` values `c_i` such that
//! `s(x) = Σ_i c_i · B_i(x)` in GCVSPL's basis, which SPLDER evaluates. Beyond the end knots the
//! natural spline continues as a polynomial of degree `m − 1`.

/// Largest half order supported without heap allocation in the evaluator (Simbody's cheap path
/// also uses 32).
pub(crate) const MAX_HALF_ORDER: usize = 32;

/// Which criterion selects the smoothing parameter (GCVSPL's `MD`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Criterion {
    /// Minimise the generalized cross-validation function (`MD = 2`; OpenSim: variance < 0).
    Gcv,
    /// Match a known error variance (`MD = 3`; variance 0 = interpolation).
    ErrorVariance(f64),
}

/// A band matrix `A(lo..=hi, 1..=ncol)` stored column-major, Fortran style.
struct Band {
    lo: isize,
    width: isize,
    data: Vec<f64>,
}

impl Band {
    fn new(lo: isize, hi: isize, ncol: usize) -> Band {
        let width = hi - lo + 1;
        Band {
            lo,
            width,
            data: vec![0.0; (width.max(0) as usize) * ncol],
        }
    }

    #[inline]
    fn at(&self, k: isize, col: isize) -> usize {
        ((k - self.lo) + (col - 1) * self.width) as usize
    }

    #[inline]
    fn get(&self, k: isize, col: isize) -> f64 {
        self.data[self.at(k, col)]
    }

    #[inline]
    fn set(&mut self, k: isize, col: isize, v: f64) {
        let i = self.at(k, col);
        self.data[i] = v;
    }
}

/// Fits the spline; returns its `n` coefficients.
///
/// The caller has checked `1 <= m <= MAX_HALF_ORDER`, `n >= 2m`, strictly increasing finite `x`,
/// finite `y`, and a finite non-negative variance for [`Criterion::ErrorVariance`]. Weights are
/// all 1, as `SimTK::SplineFitter` passes them.
pub(crate) fn fit(m: usize, x: &[f64], y: &[f64], criterion: Criterion) -> Vec<f64> {
    let n = x.len();
    let mi = m as isize;
    let ni = n as isize;
    // 1-based views
    let xs = |i: isize| x[(i - 1) as usize];

    let (md, val) = match criterion {
        Criterion::Gcv => (2, 0.0),
        Criterion::ErrorVariance(v) => (3, v),
    };

    let mut stat = [0.0f64; 7];
    let mut b = Band::new(1 - mi, mi - 1, n);
    let mut we = Band::new(-mi, mi, n);
    let mut bwe = Band::new(-mi, mi, n);
    let mut c = vec![0.0f64; n + 1]; // c[1..=n]
    let mut ys = vec![0.0f64; n + 1];
    ys[1..].copy_from_slice(y);

    // basis and weighted penalty matrices, with their mean absolute values
    let r1_basis = basis(mi, ni, &xs, &mut b);
    let mut el = prep(mi, ni, &xs, &mut we);
    el /= r1_basis;

    let mut eval = |p: f64, c: &mut Vec<f64>, stat: &mut [f64; 7]| {
        splc(
            mi, ni, &ys, md, val, p, 1e-15, c, stat, &b, &we, el, &mut bwe,
        )
    };

    const GOLDEN: f64 = 1.618033983;
    // the search below terminates for finite data; the cap guards against surprises only
    const CAP: usize = 10_000;

    let mut r1 = 1.0 / el;
    let mut r2 = r1 * 2.0;
    let mut gf2 = eval(r2, &mut c, &mut stat);
    // halve p while the criterion decreases
    let mut bracketed = false;
    for _ in 0..CAP {
        let gf1 = eval(r1, &mut c, &mut stat);
        if gf1 > gf2 {
            bracketed = true;
            break;
        }
        if stat[4] <= 0.0 {
            break;
        }
        r2 = r1;
        gf2 = gf1;
        r1 /= 2.0;
    }
    if bracketed {
        // double p while the criterion decreases
        let mut r3 = r2 * 2.0;
        let mut hit_top = false;
        let mut grown = false;
        for _ in 0..CAP {
            let gf3 = eval(r3, &mut c, &mut stat);
            if gf3 > gf2 {
                grown = true;
                break;
            }
            // GCVSPL's literal 999999999999999.88 (= this double): p at its upper clamp
            if stat[4] >= 999_999_999_999_999.9 {
                hit_top = true;
                break;
            }
            // (GCVSPL also sets r2 = r3 here; that value is never read)
            gf2 = gf3;
            r3 *= 2.0;
        }
        if grown && !hit_top {
            // golden-section search on [r1, r2]
            r2 = r3;
            let mut alpha = (r2 - r1) / GOLDEN;
            let mut r4 = r1 + alpha;
            r3 = r2 - alpha;
            let mut gf3 = eval(r3, &mut c, &mut stat);
            let mut gf4 = eval(r4, &mut c, &mut stat);
            for _ in 0..CAP {
                if gf3 <= gf4 {
                    r2 = r4;
                    let err = (r2 - r1) / (r1 + r2);
                    if err * err + 1.0 == 1.0 || err <= 1e-6 {
                        break;
                    }
                    r4 = r3;
                    gf4 = gf3;
                    alpha /= GOLDEN;
                    r3 = r2 - alpha;
                    gf3 = eval(r3, &mut c, &mut stat);
                } else {
                    r1 = r3;
                    let err = (r2 - r1) / (r1 + r2);
                    if err * err + 1.0 == 1.0 || err <= 1e-6 {
                        break;
                    }
                    r3 = r4;
                    gf3 = gf4;
                    alpha /= GOLDEN;
                    r4 = r1 + alpha;
                    gf4 = eval(r4, &mut c, &mut stat);
                }
            }
            r1 = (r1 + r2) / 2.0;
        }
    }
    // final fit with the chosen p
    eval(r1, &mut c, &mut stat);
    c.remove(0);
    c
}

/// BASIS: the band matrix of B-spline-like basis values at the knots (`b`, bands `1−m..m−1`);
/// returns their mean absolute value.
fn basis(m: isize, n: isize, x: &impl Fn(isize) -> f64, b: &mut Band) -> f64 {
    if m == 1 {
        for i in 1..=n {
            b.set(0, i, 1.0);
        }
        return 1.0;
    }
    let mm1 = m - 1;
    let mp1 = m + 1;
    let m2 = 2 * m;
    // scratch q(1−m..m)
    let mut q = vec![0.0f64; (2 * m) as usize];
    let qi = |j: isize| (j - (1 - m)) as usize;
    for l in 1..=n {
        for j in -mm1..=m {
            q[qi(j)] = 0.0;
        }
        q[qi(mm1)] = 1.0;
        if l != 1 && l != n {
            q[qi(mm1)] = 1.0 / (x(l + 1) - x(l - 1));
        }
        let arg = x(l);
        for i in 3..=m2 {
            let mut ir = mp1 - i;
            let mut v = q[qi(ir)];
            if l < i {
                for j in (l + 1)..=i {
                    let u = v;
                    v = q[qi(ir + 1)];
                    q[qi(ir)] = u + (x(j) - arg) * v;
                    ir += 1;
                }
            }
            let j1 = (l - i + 1).max(1);
            let j2 = (l - 1).min(n - i);
            if j1 <= j2 {
                if i < m2 {
                    for j in j1..=j2 {
                        let y = x(i + j);
                        let u = v;
                        v = q[qi(ir + 1)];
                        q[qi(ir)] = u + (v - u) * (y - arg) / (y - x(j));
                        ir += 1;
                    }
                } else {
                    for j in j1..=j2 {
                        let u = v;
                        v = q[qi(ir + 1)];
                        q[qi(ir)] = (arg - x(j)) * u + (x(i + j) - arg) * v;
                        ir += 1;
                    }
                }
            }
            let nmip1 = n - i + 1;
            if nmip1 < l {
                for j in nmip1..=(l - 1) {
                    let u = v;
                    v = q[qi(ir + 1)];
                    q[qi(ir)] = (arg - x(j)) * u + v;
                    ir += 1;
                }
            }
        }
        for j in -mm1..=mm1 {
            b.set(j, l, q[qi(j)]);
        }
    }
    // zero the corners outside the matrix
    for i in 1..=mm1 {
        for k in i..=mm1 {
            b.set(-k, i, 0.0);
            b.set(k, n + 1 - i, 0.0);
        }
    }
    let mut bl = 0.0;
    for i in 1..=n {
        for k in -mm1..=mm1 {
            bl += gabs(b.get(k, i));
        }
    }
    bl / n as f64
}

/// PREP: the weighted divided-difference (penalty) band matrix `we` (bands `−m..m`), stored as
/// GCVSPL's flat array; returns its mean absolute value. Weights are 1.
fn prep(m: isize, n: isize, x: &impl Fn(isize) -> f64, we: &mut Band) -> f64 {
    // flat 1-based access: element jj lives at data[jj − 1]
    let m2 = 2 * m;
    let mp1 = m + 1;
    let m2m1 = m2 - 1;
    let m2p1 = m2 + 1;
    let nm = n - m;
    let w = &mut we.data;
    let mut f1 = -1.0f64;
    if m != 1 {
        for i in 2..=m {
            f1 = -f1 * i as f64;
        }
        for i in mp1..=m2m1 {
            f1 *= i as f64;
        }
    }
    let mut i1 = 1;
    let mut i2 = m;
    let mut jm = mp1;
    for j in 1..=n {
        let mut inc = m2p1;
        let f;
        if j > nm {
            f1 = -f1;
            f = f1;
        } else if j < mp1 {
            inc = 1;
            f = f1;
        } else {
            f = f1 * (x(j + m) - x(j - m));
        }
        if j > mp1 {
            i1 += 1;
        }
        if i2 < n {
            i2 += 1;
        }
        let mut jj = jm;
        let mut ff = f;
        let mut y = x(i1);
        let i1p1 = i1 + 1;
        for i in i1p1..=i2 {
            ff /= y - x(i);
        }
        w[(jj - 1) as usize] = ff;
        jj += m2;
        let i2m1 = i2 - 1;
        if i1p1 <= i2m1 {
            for l in i1p1..=i2m1 {
                ff = f;
                y = x(l);
                for i in i1..=(l - 1) {
                    ff /= y - x(i);
                }
                for i in (l + 1)..=i2 {
                    ff /= y - x(i);
                }
                w[(jj - 1) as usize] = ff;
                jj += m2;
            }
        }
        ff = f;
        y = x(i2);
        for i in i1..=i2m1 {
            ff /= y - x(i);
        }
        w[(jj - 1) as usize] = ff;
        jm += inc;
    }
    // zero the corners
    let mut kl = 1;
    let n2m = m2p1 * n + 1;
    for i in 1..=m {
        let ku = kl + m - i;
        for k in kl..=ku {
            w[(k - 1) as usize] = 0.0;
            w[(n2m - k - 1) as usize] = 0.0;
        }
        kl += m2p1;
    }
    // divide by the weights (all 1: exact, skipped) and average
    let mut el = 0.0;
    for v in w.iter().take((m2p1 * n) as usize) {
        el += gabs(*v);
    }
    el / n as f64
}

/// SPLC: the fit for one smoothing parameter `p`; fills `c` and the statistics and returns the
/// criterion value.
#[allow(clippy::too_many_arguments)]
fn splc(
    m: isize,
    n: isize,
    y: &[f64],
    mode: i32,
    val: f64,
    p: f64,
    eps: f64,
    c: &mut [f64],
    stat: &mut [f64; 7],
    b: &Band,
    we: &Band,
    el: f64,
    bwe: &mut Band,
) -> f64 {
    // keep p·el within [eps, 1/eps]
    let mut dp = p;
    stat[4] = p;
    let pel = p * el;
    if pel < eps {
        dp = eps / el;
        stat[4] = 0.0;
    }
    if pel * eps > 1.0 {
        dp = 1.0 / (el * eps);
        stat[4] = dp;
    }
    // bwe = b + p·we
    for i in 1..=n {
        let km = -(m.min(i - 1));
        let kp = m.min(n - i);
        for l in km..=kp {
            if l.abs() == m {
                bwe.set(l, i, dp * we.get(l, i));
            } else {
                bwe.set(l, i, b.get(l, i) + dp * we.get(l, i));
            }
        }
    }
    bandet(bwe, m, n);
    bansol(bwe, y, c, m, n);
    stat[3] = trinv(we, bwe, m, n) * dp;
    let trn = stat[3] / n as f64;
    // residual mean square
    let mut esn = 0.0;
    for i in 1..=n {
        let mut dt = -y[i as usize];
        let km = -((m - 1).min(i - 1));
        let kp = (m - 1).min(n - i);
        for l in km..=kp {
            dt += b.get(l, i) * c[(i + l) as usize];
        }
        // times the data weights wx_i·wy, which are 1 (exact)
        esn += dt * dt;
    }
    esn /= n as f64;
    stat[6] = esn / trn;
    stat[1] = stat[6] / trn;
    stat[2] = esn;
    if mode.abs() != 3 {
        stat[5] = stat[6] - esn;
        match mode.abs() {
            1 => 0.0,
            2 => stat[1],
            _ => gabs(stat[3] - val),
        }
    } else {
        stat[5] = esn - val * (trn * 2.0 - 1.0);
        stat[5]
    }
}

/// BANDET: LU decomposition of the band matrix `e` in place (no pivoting).
fn bandet(e: &mut Band, m: isize, n: isize) {
    if m <= 0 {
        return;
    }
    for i in 1..=n {
        let mut di = e.get(0, i);
        let mi = m.min(i - 1);
        if mi >= 1 {
            for k in 1..=mi {
                di -= e.get(-k, i) * e.get(k, i - k);
            }
            e.set(0, i, di);
        }
        let lm = m.min(n - i);
        if lm >= 1 {
            for l in 1..=lm {
                let mut dl = e.get(-l, i + l);
                let km = (m - l).min(i - 1);
                if km >= 1 {
                    let mut du = e.get(l, i);
                    for k in 1..=km {
                        du -= e.get(-k, i) * e.get(l + k, i - k);
                        dl -= e.get(-l - k, l + i) * e.get(k, i - k);
                    }
                    e.set(l, i, du);
                }
                e.set(-l, i + l, dl / di);
            }
        }
    }
}

/// BANSOL: solves `e·c = y` with the decomposition from [`bandet`].
fn bansol(e: &Band, y: &[f64], c: &mut [f64], m: isize, n: isize) {
    let nm1 = n - 1;
    let ci = |i: isize| i as usize;
    if m < 1 {
        for i in 1..=n {
            c[ci(i)] = y[ci(i)] / e.get(0, i);
        }
        return;
    }
    if m == 1 {
        c[1] = y[1];
        for i in 2..=n {
            c[ci(i)] = y[ci(i)] - e.get(-1, i) * c[ci(i - 1)];
        }
        c[ci(n)] /= e.get(0, n);
        for i in (1..=nm1).rev() {
            c[ci(i)] = (c[ci(i)] - e.get(1, i) * c[ci(i + 1)]) / e.get(0, i);
        }
        return;
    }
    c[1] = y[1];
    for i in 2..=n {
        let mi = m.min(i - 1);
        let mut d = y[ci(i)];
        for l in 1..=mi {
            d -= e.get(-l, i) * c[ci(i - l)];
        }
        c[ci(i)] = d;
    }
    c[ci(n)] /= e.get(0, n);
    for i in (1..=nm1).rev() {
        let mi = m.min(n - i);
        let mut d = c[ci(i)];
        for l in 1..=mi {
            d -= e.get(l, i) * c[ci(i + l)];
        }
        c[ci(i)] = d / e.get(0, i);
    }
}

/// TRINV: the central `2m+1` bands of `e⁻¹` (in place) and `trace(b·e⁻¹)`.
fn trinv(b: &Band, e: &mut Band, m: isize, n: isize) -> f64 {
    e.set(0, n, 1.0 / e.get(0, n));
    for i in (1..n).rev() {
        let mi = m.min(n - i);
        let mut dd = 1.0 / e.get(0, i);
        // scratch: column n holds the row, column 1 the column of the current pivot
        for k in 1..=mi {
            e.set(k, n, e.get(k, i) * dd);
            e.set(-k, 1, e.get(-k, k + i));
        }
        dd += dd;
        for j in (1..=mi).rev() {
            let mut du = 0.0;
            let mut dl = 0.0;
            for k in 1..=mi {
                du -= e.get(k, n) * e.get(j - k, i + k);
                dl -= e.get(-k, 1) * e.get(k - j, i + j);
            }
            e.set(j, i, du);
            e.set(-j, j + i, dl);
            dd -= e.get(j, n) * dl + e.get(-j, 1) * du;
        }
        e.set(0, i, dd / 2.0);
    }
    let mut dd = 0.0;
    for i in 1..=n {
        let mn = -(m.min(i - 1));
        let mp = m.min(n - i);
        for k in mn..=mp {
            dd += b.get(k, i) * e.get(-k, k + i);
        }
    }
    for k in 1..=m {
        e.set(k, n, 0.0);
        e.set(-k, 1, 0.0);
    }
    dd
}

/// GCVSPL's `abs` macro (`x >= 0 ? x : −x`).
#[inline]
fn gabs(v: f64) -> f64 {
    if v >= 0.0 {
        v
    } else {
        -v
    }
}

/// SPLDER: derivative of order `ider` (0 = value) at `t` of the spline with half order `m`, knots
/// `x` and coefficients `c`. Allocation-free; never panics (out-of-range reads give NaN).
pub(crate) fn splder(ider: usize, m: usize, t: f64, x: &[f64], c: &[f64]) -> f64 {
    let n = x.len();
    if t.is_nan() || m == 0 || m > MAX_HALF_ORDER || c.len() != n || n == 0 {
        return f64::NAN;
    }
    let m2 = 2 * m as isize;
    // derivatives of order >= 2m vanish
    let k = m2 - ider.min(isize::MAX as usize / 4) as isize;
    if k < 1 {
        return 0.0;
    }
    let (mi, ni) = (m as isize, n as isize);
    let ider = ider as isize;
    // 1-based accessors
    let xa = |i: isize| -> f64 {
        if i >= 1 && i <= ni {
            x[(i - 1) as usize]
        } else {
            f64::NAN
        }
    };
    let mut q = [0.0f64; 2 * MAX_HALF_ORDER + 1];
    let qlen = q.len() as isize;
    macro_rules! qg {
        ($i:expr) => {{
            let i: isize = $i;
            if i >= 0 && i < qlen {
                q[i as usize]
            } else {
                f64::NAN
            }
        }};
    }
    macro_rules! qs {
        ($i:expr, $v:expr) => {{
            let i: isize = $i;
            let v: f64 = $v;
            if i >= 0 && i < qlen {
                q[i as usize] = v;
            }
        }};
    }

    // interval: x_l <= t < x_{l+1}, l = 0 before the first knot, n from the last knot on
    let l = x.partition_point(|&v| v <= t) as isize;

    let tt = t;
    let mp1 = mi + 1;
    let npm = ni + mi;
    let m2m1 = m2 - 1;
    let k1 = k - 1;
    let nk = ni - k;
    let lk = l - k;
    let lk1 = lk + 1;
    let mut jl = l + 1;
    let ju = l + m2;
    let mut ii = ni - m2;
    let mut ml = -l;
    // the 2m coefficients that act on this interval
    for j in jl..=ju {
        if j >= mp1 && j <= npm {
            let cj = c[(j - mi - 1) as usize];
            qs!(j + ml, cj);
        } else {
            qs!(j + ml, 0.0);
        }
    }

    // differentiate the coefficients ider times
    if ider > 0 {
        jl -= m2;
        ml += m2;
        for i in 1..=ider {
            jl += 1;
            ii += 1;
            let j1 = jl.max(1);
            let j2 = l.min(ii);
            let mi2 = m2 - i;
            let mut j = j2 + 1;
            if j1 <= j2 {
                for _ in j1..=j2 {
                    j -= 1;
                    let jm = ml + j;
                    let v = (qg!(jm) - qg!(jm - 1)) / (xa(j + mi2) - xa(j));
                    qs!(jm, v);
                }
            }
            if jl >= 1 {
                continue;
            }
            let i1 = i + 1;
            let mut j = ml + 1;
            if i1 <= ml {
                for _ in i1..=ml {
                    j -= 1;
                    let v = -qg!(j - 1);
                    qs!(j, v);
                }
            }
        }
        for j in 1..=k {
            let v = qg!(j + ider);
            qs!(j, v);
        }
    }

    // de Boor-style recurrence down to one value
    if k1 >= 1 {
        for i in 1..=k1 {
            let nki = nk + i;
            let mut ir = k;
            let mut jj = l;
            let ki = k - i;
            let nki1 = nki + 1;
            if l >= nki1 {
                for _ in nki1..=l {
                    let v = qg!(ir - 1) + (tt - xa(jj)) * qg!(ir);
                    qs!(ir, v);
                    jj -= 1;
                    ir -= 1;
                }
            }
            let lk1i = lk1 + i;
            let j1 = lk1i.max(1);
            let j2 = l.min(nki);
            if j1 <= j2 {
                for _ in j1..=j2 {
                    let xjki = xa(jj + ki);
                    let z = qg!(ir);
                    let v = z + (xjki - tt) * (qg!(ir - 1) - z) / (xjki - xa(jj));
                    qs!(ir, v);
                    ir -= 1;
                    jj -= 1;
                }
            }
            if lk1i <= 0 {
                jj = ki;
                let lk1i1 = 1 - lk1i;
                for _ in 1..=lk1i1 {
                    let v = qg!(ir) + (xa(jj) - tt) * qg!(ir - 1);
                    qs!(ir, v);
                    jj -= 1;
                    ir -= 1;
                }
            }
        }
    }

    let mut z = qg!(k);
    if ider > 0 {
        for j in k..=m2m1 {
            z *= j as f64;
        }
    }
    z
}
