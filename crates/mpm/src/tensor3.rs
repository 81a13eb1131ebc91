//! Small fixed-size 3-vectors and 3x3 tensors for the per-point kernels: plain arrays so the
//! hot loops stay free of allocation and generic dispatch. Symmetric tensors are stored in
//! Voigt order `[xx, yy, zz, yz, xz, xy]`.

/// A 3-vector.
pub type Vec3 = [f64; 3];
/// A 3x3 tensor, row-major: `m[i][j]`.
pub type Mat3 = [[f64; 3]; 3];
/// A symmetric 3x3 tensor in Voigt order `[xx, yy, zz, yz, xz, xy]`.
pub type Sym3 = [f64; 6];

/// The identity tensor.
pub const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
/// The zero tensor.
pub const ZERO: Mat3 = [[0.0; 3]; 3];

/// `a . b`.
#[inline]
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `|a|`.
#[inline]
pub fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// `a x b`.
#[inline]
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a (x) b`, the dyad `a_i b_j`.
#[inline]
pub fn outer(a: Vec3, b: Vec3) -> Mat3 {
    [
        [a[0] * b[0], a[0] * b[1], a[0] * b[2]],
        [a[1] * b[0], a[1] * b[1], a[1] * b[2]],
        [a[2] * b[0], a[2] * b[1], a[2] * b[2]],
    ]
}

/// `a b` (matrix product).
#[inline]
pub fn mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut c = ZERO;
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    c
}

/// `a v`.
#[inline]
pub fn mul_vec(a: &Mat3, v: Vec3) -> Vec3 {
    [dot(a[0], v), dot(a[1], v), dot(a[2], v)]
}

/// `a^T`.
#[inline]
pub fn transpose(a: &Mat3) -> Mat3 {
    [
        [a[0][0], a[1][0], a[2][0]],
        [a[0][1], a[1][1], a[2][1]],
        [a[0][2], a[1][2], a[2][2]],
    ]
}

/// `a + s b`.
#[inline]
pub fn add_scaled(a: &Mat3, s: f64, b: &Mat3) -> Mat3 {
    let mut c = *a;
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] += s * b[i][j];
        }
    }
    c
}

/// `det a`.
#[inline]
pub fn det(a: &Mat3) -> f64 {
    a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
        - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
}

/// The symmetric part `(a + a^T)/2` in Voigt order.
#[inline]
pub fn sym(a: &Mat3) -> Sym3 {
    [
        a[0][0],
        a[1][1],
        a[2][2],
        0.5 * (a[1][2] + a[2][1]),
        0.5 * (a[0][2] + a[2][0]),
        0.5 * (a[0][1] + a[1][0]),
    ]
}

/// The skew part `(a - a^T)/2`.
#[inline]
pub fn skew(a: &Mat3) -> Mat3 {
    let mut w = ZERO;
    for i in 0..3 {
        for j in 0..3 {
            w[i][j] = 0.5 * (a[i][j] - a[j][i]);
        }
    }
    w
}

/// A Voigt symmetric tensor as a full matrix.
#[inline]
pub fn sym_to_mat(s: &Sym3) -> Mat3 {
    [[s[0], s[5], s[4]], [s[5], s[1], s[3]], [s[4], s[3], s[2]]]
}

/// `s : d` for two symmetric tensors (shear terms counted twice).
#[inline]
pub fn sym_contract(s: &Sym3, d: &Sym3) -> f64 {
    s[0] * d[0] + s[1] * d[1] + s[2] * d[2] + 2.0 * (s[3] * d[3] + s[4] * d[4] + s[5] * d[5])
}

/// `s v` for a symmetric `s`.
#[inline]
pub fn sym_mul_vec(s: &Sym3, v: Vec3) -> Vec3 {
    [
        s[0] * v[0] + s[5] * v[1] + s[4] * v[2],
        s[5] * v[0] + s[1] * v[1] + s[3] * v[2],
        s[4] * v[0] + s[3] * v[1] + s[2] * v[2],
    ]
}

/// `r s r^T` for a symmetric `s` (the rotation of a stress to a new frame).
#[inline]
pub fn sym_rotate(r: &Mat3, s: &Sym3) -> Sym3 {
    let t = mul(r, &sym_to_mat(s));
    // only the six independent entries of t r^T
    let e = |i: usize, j: usize| t[i][0] * r[j][0] + t[i][1] * r[j][1] + t[i][2] * r[j][2];
    [e(0, 0), e(1, 1), e(2, 2), e(1, 2), e(0, 2), e(0, 1)]
}

/// The in-surface projector `I_s = I - n (x) n` of a unit normal `n`.
#[inline]
pub fn in_surface_projector(n: Vec3) -> Mat3 {
    add_scaled(&IDENTITY, -1.0, &outer(n, n))
}

/// The maximum absolute entry of a tensor.
pub fn max_abs(a: &Mat3) -> f64 {
    a.iter()
        .flat_map(|r| r.iter())
        .fold(0.0_f64, |m, &x| m.max(x.abs()))
}

/// Rotation part of the polar decomposition `a = R U` of an invertible tensor with positive
/// determinant, by Newton's iteration `X <- (X + X^{-T})/2` (Higham 1986), which converges
/// quadratically; the near-identity increments `I + dt L` of a time step need two or three
/// iterations (the last correction below 1e-8). Far from the identity a determinant scaling `|det X|^(-1/3)` is applied.
pub fn polar_rotation(a: &Mat3) -> Mat3 {
    let mut x = *a;
    for it in 0..40 {
        let d = det(&x);
        if d.abs() < 1e-300 || !d.is_finite() {
            return IDENTITY;
        }
        // inverse transpose = cofactor / det
        let cof = [
            [
                x[1][1] * x[2][2] - x[1][2] * x[2][1],
                x[1][2] * x[2][0] - x[1][0] * x[2][2],
                x[1][0] * x[2][1] - x[1][1] * x[2][0],
            ],
            [
                x[0][2] * x[2][1] - x[0][1] * x[2][2],
                x[0][0] * x[2][2] - x[0][2] * x[2][0],
                x[0][1] * x[2][0] - x[0][0] * x[2][1],
            ],
            [
                x[0][1] * x[1][2] - x[0][2] * x[1][1],
                x[0][2] * x[1][0] - x[0][0] * x[1][2],
                x[0][0] * x[1][1] - x[0][1] * x[1][0],
            ],
        ];
        let g = if it < 4 && (d - 1.0).abs() > 0.1 {
            d.abs().powf(-1.0 / 3.0)
        } else {
            1.0
        };
        let inv = 1.0 / (g * d);
        let mut change = 0.0_f64;
        for i in 0..3 {
            for j in 0..3 {
                let n = 0.5 * (g * x[i][j] + cof[i][j] * inv);
                change = change.max((n - x[i][j]).abs());
                x[i][j] = n;
            }
        }
        // quadratic convergence: once a correction is below 1e-8 the next one would be
        // ~1e-16, below the round-off of the O(1) entries, so it is not computed
        if change < 1e-8 {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polar_rotation_recovers_a_rotation_times_stretch() {
        let c = 0.3_f64.cos();
        let s = 0.3_f64.sin();
        let r = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
        let u = [[1.1, 0.05, 0.0], [0.05, 0.9, 0.02], [0.0, 0.02, 1.03]];
        let a = mul(&r, &u);
        let got = polar_rotation(&a);
        for i in 0..3 {
            for j in 0..3 {
                assert!((got[i][j] - r[i][j]).abs() < 1e-13, "{got:?}");
            }
        }
    }

    #[test]
    fn rotating_a_stress_keeps_its_invariants() {
        let c = 0.7_f64.cos();
        let s = 0.7_f64.sin();
        let r = [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]];
        let sig = [1.0, 2.0, 3.0, 0.5, -0.25, 0.125];
        let rot = sym_rotate(&r, &sig);
        let tr = |x: &Sym3| x[0] + x[1] + x[2];
        assert!((tr(&rot) - tr(&sig)).abs() < 1e-14);
        assert!((sym_contract(&rot, &rot) - sym_contract(&sig, &sig)).abs() < 1e-13);
    }
}
