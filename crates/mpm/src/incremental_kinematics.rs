//! The frame rotation of the stress over one step for groups of [`LANES`] points at a time:
//! `sigma <- R sigma R^T` with `R` the rotation of the polar decomposition of the increment
//! `I + dt L` (Dienes 1979) or the Hughes & Winget (1980) rotation of the spin.
//!
//! The arithmetic is laid out lane by lane (`[f64; LANES]` per tensor component) so that the
//! compiler issues packed instructions and the independent points of a group hide each
//! other's latencies (the divisions of the Newton polar iteration). Every lane performs the
//! operations of the one-point functions of [`crate::tensor3`] in the same order (equal to
//! round-off, and bit for bit where the one-point polar iteration takes two steps), and a
//! lane's result does not depend on the other points of its group.

use crate::solid_body::FrameRotation;
use crate::tensor3::{Mat3, Sym3};

/// Points per group.
pub const LANES: usize = 4;

type Lane = [f64; LANES];
type LaneMat = [[Lane; 3]; 3];
type LaneSym = [Lane; 6];

/// `det` of each lane, from the cofactors of its first row (the same operations as
/// [`crate::tensor3::det`]).
#[inline(always)]
fn cofactors(x: &LaneMat) -> (LaneMat, Lane) {
    let mut cof = [[[0.0; LANES]; 3]; 3];
    let mut d = [0.0; LANES];
    for q in 0..LANES {
        let m0 = x[1][1][q] * x[2][2][q] - x[1][2][q] * x[2][1][q];
        let m1 = x[1][0][q] * x[2][2][q] - x[1][2][q] * x[2][0][q];
        let m2 = x[1][0][q] * x[2][1][q] - x[1][1][q] * x[2][0][q];
        d[q] = x[0][0][q] * m0 - x[0][1][q] * m1 + x[0][2][q] * m2;
        cof[0][0][q] = m0;
        cof[0][1][q] = x[1][2][q] * x[2][0][q] - x[1][0][q] * x[2][2][q];
        cof[0][2][q] = m2;
        cof[1][0][q] = x[0][2][q] * x[2][1][q] - x[0][1][q] * x[2][2][q];
        cof[1][1][q] = x[0][0][q] * x[2][2][q] - x[0][2][q] * x[2][0][q];
        cof[1][2][q] = x[0][1][q] * x[2][0][q] - x[0][0][q] * x[2][1][q];
        cof[2][0][q] = x[0][1][q] * x[1][2][q] - x[0][2][q] * x[1][1][q];
        cof[2][1][q] = x[0][2][q] * x[1][0][q] - x[0][0][q] * x[1][2][q];
        cof[2][2][q] = x[0][0][q] * x[1][1][q] - x[0][1][q] * x[1][0][q];
    }
    (cof, d)
}

/// One Newton step `X <- (X + X^-T) / 2` of each lane (Higham 1986; no determinant
/// scaling).
#[inline(always)]
fn newton_step(x: &LaneMat) -> LaneMat {
    let (cof, d) = cofactors(x);
    let mut half_inv = [0.0; LANES];
    for q in 0..LANES {
        half_inv[q] = 0.5 / d[q];
    }
    let mut n = [[[0.0; LANES]; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            for q in 0..LANES {
                n[i][j][q] = 0.5 * x[i][j][q] + cof[i][j][q] * half_inv[q];
            }
        }
    }
    n
}

/// Below this largest entry of the stretch rate `dt sym(L)` two unscaled Newton steps give
/// the rotation to round-off: the error of the iterate is about `e^2 / 2` after the first
/// and `e^4 / 8` after the second step for a stretch `U = I + e` (`(2e-4)^4 / 8 = 2e-16`).
const TWO_STEP_STRETCH: f64 = 2e-4;

/// The rotation `R` of the polar decomposition of each lane's increment `a = I + dt L` (the
/// same as [`crate::tensor3::polar_rotation`] to round-off). For the near-identity
/// increments of a time step two Newton steps suffice ([`TWO_STEP_STRETCH`]): they are
/// formed for all lanes without branches; a lane with a larger stretch increment is handed
/// to the iterating one-point function.
/// Whether two Newton steps give the rotation for a largest stretch-rate entry `e` over
/// `dt` (false for a non-finite `e`).
#[inline(always)]
fn two_steps_suffice(e: f64, dt: f64) -> bool {
    e * dt.abs() < TWO_STEP_STRETCH
}

#[inline(always)]
fn polar_rotation_lanes(a: &LaneMat, dt: f64, l: &LaneMat) -> LaneMat {
    let mut far = false;
    for q in 0..LANES {
        let mut e = (l[0][0][q].abs().max(l[1][1][q].abs())).max(l[2][2][q].abs());
        e = e.max((0.5 * (l[1][2][q] + l[2][1][q])).abs());
        e = e.max((0.5 * (l[0][2][q] + l[2][0][q])).abs());
        e = e.max((0.5 * (l[0][1][q] + l[1][0][q])).abs());
        // (also catches a non-finite gradient)
        far |= !two_steps_suffice(e, dt);
    }
    let mut out = newton_step(&newton_step(a));
    if far {
        iterate_far_lanes(a, dt, l, &mut out);
    }
    out
}

/// The lanes of [`polar_rotation_lanes`] with a large stretch increment, by the iterating
/// one-point function.
#[cold]
#[inline(never)]
fn iterate_far_lanes(a: &LaneMat, dt: f64, l: &LaneMat, out: &mut LaneMat) {
    for q in 0..LANES {
        let d: Mat3 = std::array::from_fn(|i| std::array::from_fn(|j| l[i][j][q]));
        let e = crate::tensor3::max_abs(&crate::tensor3::sym_to_mat(&crate::tensor3::sym(&d)));
        if !two_steps_suffice(e, dt) {
            let m: Mat3 = std::array::from_fn(|i| std::array::from_fn(|j| a[i][j][q]));
            let r = crate::tensor3::polar_rotation(&m);
            for i in 0..3 {
                for j in 0..3 {
                    out[i][j][q] = r[i][j];
                }
            }
        }
    }
}

/// [`crate::tensor3::sym_rotate`] of each lane: `r s r^T`.
#[inline(always)]
fn sym_rotate_lanes(r: &LaneMat, s: &LaneSym) -> LaneSym {
    // the full matrix of s
    let idx = [[0, 5, 4], [5, 1, 3], [4, 3, 2]];
    let mut t = [[[0.0; LANES]; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            for q in 0..LANES {
                t[i][j][q] = r[i][0][q] * s[idx[0][j]][q]
                    + r[i][1][q] * s[idx[1][j]][q]
                    + r[i][2][q] * s[idx[2][j]][q];
            }
        }
    }
    let pairs = [(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)];
    let mut out = [[0.0; LANES]; 6];
    for (c, &(i, j)) in pairs.iter().enumerate() {
        for q in 0..LANES {
            out[c][q] = t[i][0][q] * r[j][0][q] + t[i][1][q] * r[j][1][q] + t[i][2][q] * r[j][2][q];
        }
    }
    out
}

/// Rotates the stresses `stress` (at most [`LANES`]) of the points with velocity gradients
/// `ls` over `dt` (as [`crate::tensor3::sym_rotate`] with [`crate::tensor3::polar_rotation`]
/// of `I + dt L`, or with [`crate::solid_body::hughes_winget`]).
#[inline(always)]
pub(crate) fn rotate_stresses(rotation: FrameRotation, dt: f64, ls: &[Mat3], stress: &mut [Sym3]) {
    let n = ls.len().min(stress.len()).min(LANES);
    if rotation == FrameRotation::None {
        return;
    }
    let mut l = [[[0.0; LANES]; 3]; 3];
    let mut s = [[0.0; LANES]; 6];
    for q in 0..n {
        for i in 0..3 {
            for j in 0..3 {
                l[i][j][q] = ls[q][i][j];
            }
        }
        for c in 0..6 {
            s[c][q] = stress[q][c];
        }
    }
    let r = if rotation == FrameRotation::Dienes {
        // I + dt L
        let mut inc = [[[0.0; LANES]; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let e = if i == j { 1.0 } else { 0.0 };
                for q in 0..LANES {
                    inc[i][j][q] = e + dt * l[i][j][q];
                }
            }
        }
        polar_rotation_lanes(&inc, dt, &l)
    } else {
        let mut r = [[[0.0; LANES]; 3]; 3];
        for q in 0..n {
            let rq = crate::solid_body::hughes_winget(&ls[q], dt);
            for i in 0..3 {
                for j in 0..3 {
                    r[i][j][q] = rq[i][j];
                }
            }
        }
        r
    };
    let s = sym_rotate_lanes(&r, &s);
    for q in 0..n {
        for c in 0..6 {
            stress[q][c] = s[c][q];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tensor3::{IDENTITY, add_scaled, polar_rotation, sym_rotate};

    #[test]
    fn lanes_reproduce_the_one_point_rotation_bit_for_bit() {
        let dt = 1e-3;
        let mut ls: [Mat3; LANES] = std::array::from_fn(|q| {
            let s = 1.0 + q as f64;
            [
                [0.3 * s, -2.0, 0.1],
                [1.7, -0.2 * s, 0.05 * s],
                [-0.4, 0.9, 0.6 / s],
            ]
        });
        // one lane far from the identity (iterated, with the determinant scaling), one tiny
        ls[2] = [[300.0, 20.0, 0.0], [-10.0, 50.0, 4.0], [0.0, 1.0, -200.0]];
        ls[3] = [[1e-9, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
        let sigma = [1.0, 2.0, 3.0, 0.5, -0.25, 0.125];
        for rotation in [
            FrameRotation::Dienes,
            FrameRotation::HughesWinget,
            FrameRotation::None,
        ] {
            for n in [LANES, 3] {
                let mut s = [sigma; LANES];
                rotate_stresses(rotation, dt, &ls[..n], &mut s[..n]);
                for q in 0..n {
                    let r = match rotation {
                        FrameRotation::Dienes => polar_rotation(&add_scaled(&IDENTITY, dt, &ls[q])),
                        FrameRotation::HughesWinget => crate::solid_body::hughes_winget(&ls[q], dt),
                        FrameRotation::None => IDENTITY,
                    };
                    let e = sym_rotate(&r, &sigma);
                    assert_eq!(
                        s[q].map(f64::to_bits),
                        e.map(f64::to_bits),
                        "{rotation:?} {q}"
                    );
                }
            }
        }
    }
}
