//! Small dense linear algebra for the orbit tools: eigenvalues of a real matrix (N ≤ 8 in
//! practice), linear solves and determinants.
//!
//! The eigenvalues follow the EISPACK route as Press, Teukolsky, Vetterling & Flannery give it
//! (*Numerical Recipes in C*, 2nd ed., 1992, §11.5–11.6: `balanc`, `elmhes`, `hqr`): balancing by
//! powers of two (an exact similarity), reduction to upper Hessenberg form by stabilised
//! elementary similarity transformations, then Francis double-shift QR with exceptional shifts
//! after 10 and 20 iterations without deflation.

// Index loops over several rows of one matrix read as the algorithm's formulas.
#![allow(clippy::needless_range_loop)]

use thiserror::Error;

/// A complex number `re + i·im`: a Floquet multiplier or an eigenvalue.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// `re + i·im`.
    pub fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }

    /// Modulus |z|.
    pub fn modulus(&self) -> f64 {
        self.re.hypot(self.im)
    }

    /// Argument in (−π, π] (rad).
    pub fn argument(&self) -> f64 {
        self.im.atan2(self.re)
    }

    /// Whether the imaginary part is zero (a real eigenvalue: the QR iteration returns real
    /// eigenvalues with an exactly zero imaginary part).
    pub fn is_real(&self) -> bool {
        self.im == 0.0
    }
}

/// Why the eigenvalues could not be computed.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum EigenError {
    /// The matrix has a NaN or infinite entry.
    #[error("matrix entry ({row}, {column}) is not finite: {value}")]
    NonFinite {
        /// Row index (0-based).
        row: usize,
        /// Column index (0-based).
        column: usize,
        /// The entry.
        value: f64,
    },
    /// The QR iteration did not deflate an eigenvalue within 30 iterations.
    #[error("QR iteration did not converge for eigenvalue {index} after 30 iterations")]
    NoConvergence {
        /// Index (0-based) of the trailing eigenvalue being sought.
        index: usize,
    },
}

/// Eigenvalues of the real square matrix `a`, sorted by decreasing modulus (a complex pair is
/// listed with the positive imaginary part first). Real eigenvalues have `im == 0.0` exactly.
pub fn eigenvalues<const N: usize>(a: &[[f64; N]; N]) -> Result<Vec<Complex>, EigenError> {
    for (row, r) in a.iter().enumerate() {
        for (column, &value) in r.iter().enumerate() {
            if !value.is_finite() {
                return Err(EigenError::NonFinite { row, column, value });
            }
        }
    }
    let mut h: Vec<Vec<f64>> = a.iter().map(|r| r.to_vec()).collect();
    balance(&mut h);
    reduce_to_hessenberg(&mut h);
    let mut out = hessenberg_qr(&mut h)?;
    out.sort_by(|p, q| {
        q.modulus()
            .total_cmp(&p.modulus())
            .then(q.im.total_cmp(&p.im))
    });
    Ok(out)
}

/// Balances `a` in place by diagonal similarity with powers of two, so that rows and columns
/// have comparable norms (NR §11.5 `balanc`; exact in floating point).
fn balance(a: &mut [Vec<f64>]) {
    const RADIX: f64 = 2.0;
    let n = a.len();
    let mut done = false;
    while !done {
        done = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in (0..n).filter(|&j| j != i) {
                c += a[j][i].abs();
                r += a[i][j].abs();
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            while c < r / RADIX {
                f *= RADIX;
                c *= RADIX * RADIX;
            }
            while c > r * RADIX {
                f /= RADIX;
                c /= RADIX * RADIX;
            }
            if (c + r) / f < 0.95 * s {
                done = false;
                for v in a[i].iter_mut() {
                    *v /= f;
                }
                for row in a.iter_mut() {
                    row[i] *= f;
                }
            }
        }
    }
}

/// Reduces `a` to upper Hessenberg form by elimination with pivoting (NR §11.5 `elmhes`), and
/// zeroes what lies below the subdiagonal.
fn reduce_to_hessenberg(a: &mut [Vec<f64>]) {
    let n = a.len();
    for m in 1..n.saturating_sub(1) {
        let mut x = 0.0_f64;
        let mut pivot = m;
        for (j, row) in a.iter().enumerate().skip(m) {
            if row[m - 1].abs() > x.abs() {
                x = row[m - 1];
                pivot = j;
            }
        }
        if pivot != m {
            a.swap(pivot, m);
            for row in a.iter_mut() {
                row.swap(pivot, m);
            }
        }
        if x != 0.0 {
            for i in m + 1..n {
                let y = a[i][m - 1] / x;
                if y != 0.0 {
                    a[i][m - 1] = 0.0;
                    for j in m..n {
                        a[i][j] -= y * a[m][j];
                    }
                    for row in a.iter_mut() {
                        row[m] += y * row[i];
                    }
                }
            }
        }
    }
}

/// The eigenvalues of the upper Hessenberg matrix `a` (destroyed) by Francis double-shift QR
/// (NR §11.6 `hqr`, indices shifted to 0-based).
#[allow(clippy::many_single_char_names)] // the algorithm's own names
fn hessenberg_qr(a: &mut [Vec<f64>]) -> Result<Vec<Complex>, EigenError> {
    let n = a.len();
    let mut out = vec![Complex::default(); n];
    let mut norm = 0.0;
    for (i, row) in a.iter().enumerate() {
        for v in &row[i.saturating_sub(1)..] {
            norm += v.abs();
        }
    }
    // `nn` is one past the trailing row still active.
    let mut nn = n;
    let mut t = 0.0;
    while nn >= 1 {
        let mut its = 0;
        loop {
            let last = nn - 1;
            // Look for a negligible subdiagonal element.
            let mut l = last;
            while l >= 1 {
                let mut s = a[l - 1][l - 1].abs() + a[l][l].abs();
                if s == 0.0 {
                    s = norm;
                }
                if a[l][l - 1].abs() + s == s {
                    a[l][l - 1] = 0.0;
                    break;
                }
                l -= 1;
            }
            let mut x = a[last][last];
            if l == last {
                out[last] = Complex::new(x + t, 0.0);
                nn -= 1;
                break;
            }
            let mut y = a[last - 1][last - 1];
            let mut w = a[last][last - 1] * a[last - 1][last];
            if l == last - 1 {
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let z = q.abs().sqrt();
                x += t;
                if q >= 0.0 {
                    let z = p + z.copysign(p);
                    out[last - 1] = Complex::new(x + z, 0.0);
                    out[last] = Complex::new(if z != 0.0 { x - w / z } else { x + z }, 0.0);
                } else {
                    out[last - 1] = Complex::new(x + p, z);
                    out[last] = Complex::new(x + p, -z);
                }
                nn -= 2;
                break;
            }
            if its == 30 {
                return Err(EigenError::NoConvergence { index: last });
            }
            if its == 10 || its == 20 {
                // Exceptional shift.
                t += x;
                for (i, row) in a.iter_mut().enumerate().take(nn) {
                    row[i] -= x;
                }
                let s = a[last][last - 1].abs() + a[last - 1][last - 2].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            double_shift_sweep(a, l, last, x, y, w);
        }
    }
    Ok(out)
}

/// One Francis double-shift QR sweep on rows/columns `l..=last` of the Hessenberg matrix `a`,
/// with shifts whose sum is `x + y` and product `x·y − w`.
#[allow(clippy::many_single_char_names)] // the algorithm's own names
fn double_shift_sweep(a: &mut [Vec<f64>], l: usize, last: usize, x: f64, y: f64, w: f64) {
    // Look for two consecutive small subdiagonal elements.
    let (mut p, mut q, mut r);
    let mut m = last - 2;
    loop {
        let z = a[m][m];
        let rr = x - z;
        let s = y - z;
        p = (rr * s - w) / a[m + 1][m] + a[m][m + 1];
        q = a[m + 1][m + 1] - z - rr - s;
        r = a[m + 2][m + 1];
        let s = p.abs() + q.abs() + r.abs();
        p /= s;
        q /= s;
        r /= s;
        if m == l {
            break;
        }
        let u = a[m][m - 1].abs() * (q.abs() + r.abs());
        let v = p.abs() * (a[m - 1][m - 1].abs() + z.abs() + a[m + 1][m + 1].abs());
        if u + v == v {
            break;
        }
        m -= 1;
    }
    for i in m + 2..=last {
        a[i][i - 2] = 0.0;
        if i != m + 2 {
            a[i][i - 3] = 0.0;
        }
    }
    let mut xx = 0.0;
    for k in m..last {
        if k != m {
            p = a[k][k - 1];
            q = a[k + 1][k - 1];
            r = if k != last - 1 { a[k + 2][k - 1] } else { 0.0 };
            xx = p.abs() + q.abs() + r.abs();
            if xx != 0.0 {
                p /= xx;
                q /= xx;
                r /= xx;
            }
        }
        let s = (p * p + q * q + r * r).sqrt().copysign(p);
        if s == 0.0 {
            continue;
        }
        if k == m {
            if l != m {
                a[k][k - 1] = -a[k][k - 1];
            }
        } else {
            a[k][k - 1] = -s * xx;
        }
        p += s;
        let (hx, hy, hz) = (p / s, q / s, r / s);
        q /= p;
        r /= p;
        for j in k..=last {
            let mut pp = a[k][j] + q * a[k + 1][j];
            if k != last - 1 {
                pp += r * a[k + 2][j];
                a[k + 2][j] -= pp * hz;
            }
            a[k + 1][j] -= pp * hy;
            a[k][j] -= pp * hx;
        }
        let upper = last.min(k + 3);
        for row in a.iter_mut().take(upper + 1).skip(l) {
            let mut pp = hx * row[k] + hy * row[k + 1];
            if k != last - 1 {
                pp += hz * row[k + 2];
                row[k + 2] -= pp * r;
            }
            row[k + 1] -= pp * q;
            row[k] -= pp;
        }
    }
}

/// Solves `a x = b` by Gaussian elimination with partial pivoting; `None` if `a` is singular
/// to working precision (a zero pivot) or the result is not finite.
pub fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for k in 0..n {
        let pivot = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
        if a[pivot][k] == 0.0 {
            return None;
        }
        a.swap(k, pivot);
        b.swap(k, pivot);
        for i in k + 1..n {
            let f = a[i][k] / a[k][k];
            if f != 0.0 {
                for j in k..n {
                    a[i][j] -= f * a[k][j];
                }
                b[i] -= f * b[k];
            }
        }
    }
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * b[j]).sum();
        b[k] = (b[k] - s) / a[k][k];
    }
    b.iter().all(|v| v.is_finite()).then_some(b)
}

/// Determinant of a square matrix by Gaussian elimination with partial pivoting.
pub fn determinant(mut a: Vec<Vec<f64>>) -> f64 {
    let n = a.len();
    let mut det = 1.0;
    for k in 0..n {
        let pivot = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap_or(k);
        if a[pivot][k] == 0.0 {
            return 0.0;
        }
        if pivot != k {
            a.swap(k, pivot);
            det = -det;
        }
        det *= a[k][k];
        for i in k + 1..n {
            let f = a[i][k] / a[k][k];
            for j in k..n {
                a[i][j] -= f * a[k][j];
            }
        }
    }
    det
}

/// `det(M − σ I)` for a real shift σ: the fold (σ = 1) and period-doubling (σ = −1) test
/// functions of a monodromy matrix.
pub fn shifted_determinant<const N: usize>(m: &[[f64; N]; N], sigma: f64) -> f64 {
    let mut a: Vec<Vec<f64>> = m.iter().map(|r| r.to_vec()).collect();
    for (i, row) in a.iter_mut().enumerate() {
        row[i] -= sigma;
    }
    determinant(a)
}

/// A unit vector `v` with `M v ≈ σ v` for a real eigenvalue σ of `m`, by inverse iteration with
/// the shift nudged by `1e-9·(1 + |σ|)` off σ; `None` if the solves fail.
pub fn real_eigenvector<const N: usize>(m: &[[f64; N]; N], sigma: f64) -> Option<[f64; N]> {
    let shift = sigma + 1e-9 * (1.0 + sigma.abs());
    let mut a: Vec<Vec<f64>> = m.iter().map(|r| r.to_vec()).collect();
    for (i, row) in a.iter_mut().enumerate() {
        row[i] -= shift;
    }
    let mut v: Vec<f64> = (0..N).map(|i| 1.0 + 0.1 * i as f64).collect();
    for _ in 0..3 {
        v = solve(a.clone(), v)?;
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm == 0.0 {
            return None;
        }
        v.iter_mut().for_each(|x| *x /= norm);
    }
    let mut out = [0.0; N];
    out.copy_from_slice(&v);
    Some(out)
}
