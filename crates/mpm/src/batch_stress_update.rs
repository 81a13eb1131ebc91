//! The stress update of a batch of [`BATCH`] solid points at a time (METHOD step 6): the
//! constitutive update ([`StressUpdate::update_batch`]), the frame rotation
//! ([`rotate_stress_batch`]), the deformation gradient `F <- (I + dt L) F` (where it is
//! tracked, [`crate::SolidSettings::track_deformation_gradient`]), the volume
//! `V <- V det(I + dt L)` and the stress power `V sigma : d` (midpoint in time).
//!
//! Each stage is one loop over the batch's points with a branch-free body, which the
//! compiler vectorises across points. Every point performs the operations of the one-point
//! functions of [`crate::tensor3`] in their order, so a point's result does not depend on
//! the other points of its batch (nor on the thread count).

use crate::incremental_kinematics::{BatchMat, BatchSym, point_of, rotate_stress_batch};
use crate::material_response::{PointHistory, StressUpdate};
use crate::solid_body::FrameRotation;
use crate::tensor3::{Mat3, Sym3};

pub use crate::incremental_kinematics::BATCH;

/// `sym(l)` of each point (Voigt order, as [`crate::tensor3::sym`]).
#[inline(always)]
pub(crate) fn sym_batch(l: &BatchMat) -> BatchSym {
    let mut d = [[0.0; BATCH]; 6];
    for q in 0..BATCH {
        d[0][q] = l[0][0][q];
        d[1][q] = l[1][1][q];
        d[2][q] = l[2][2][q];
        d[3][q] = 0.5 * (l[1][2][q] + l[2][1][q]);
        d[4][q] = 0.5 * (l[0][2][q] + l[2][0][q]);
        d[5][q] = 0.5 * (l[0][1][q] + l[1][0][q]);
    }
    d
}

/// The stress update of a full batch of points from their velocity gradients `l`:
/// stresses `ss`, histories `hs`, deformation gradients `fs` (left alone unless
/// `TRACK_F`), volumes `vs` and internal
/// energies `es`. On a constitutive error, the index in the batch and the error (the step
/// has then failed).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn update_batch_stress<M: StressUpdate, const TRACK_F: bool>(
    model: &M,
    rotation: FrameRotation,
    dt: f64,
    l: &BatchMat,
    ss: &mut [Sym3; BATCH],
    hs: &mut [PointHistory; BATCH],
    fs: &mut [Mat3; BATCH],
    vs: &mut [f64; BATCH],
    es: &mut [f64; BATCH],
) -> Result<(), (usize, constitutive::SolidError)> {
    let mut s: BatchSym = [[0.0; BATCH]; 6];
    for q in 0..BATCH {
        for c in 0..6 {
            s[c][q] = ss[q][c];
        }
    }
    let d = sym_batch(l);
    model.update_batch(&mut s, hs, &d, dt)?;
    rotate_stress_batch(rotation, dt, l, &mut s);
    // (point by point: the same operations on batch arrays, `F` transposed in and out,
    // measured 28 ns per point slower)
    for q in 0..BATCH {
        let lq = point_of(l, q);
        // I + dt L
        let inc: Mat3 = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let e = if i == j { 1.0 } else { 0.0 };
                e + dt * lq[i][j]
            })
        });
        if TRACK_F {
            let f = fs[q];
            fs[q] = crate::tensor3::mul(&inc, &f);
        }
        let v_old = vs[q];
        let v_new = v_old * crate::tensor3::det(&inc);
        // stress power `0.5 (V_old + V_new) sigma_mid : d dt`
        let m = |c: usize| 0.5 * (ss[q][c] + s[c][q]);
        let power = m(0) * d[0][q]
            + m(1) * d[1][q]
            + m(2) * d[2][q]
            + 2.0 * (m(3) * d[3][q] + m(4) * d[4][q] + m(5) * d[5][q]);
        es[q] += 0.5 * (v_old + v_new) * power * dt;
        vs[q] = v_new;
        for c in 0..6 {
            ss[q][c] = s[c][q];
        }
    }
    Ok(())
}

/// [`update_batch_stress`] of the first `ss.len() < BATCH` points of a batch (`l` has
/// `BATCH` points, those past `ss.len()` ignored): the points are copied into a full batch
/// whose remaining places repeat the last point, and back.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn update_partial_batch_stress<M: StressUpdate>(
    model: &M,
    rotation: FrameRotation,
    track_f: bool,
    dt: f64,
    l: &BatchMat,
    ss: &mut [Sym3],
    hs: &mut [PointHistory],
    fs: &mut [Mat3],
    vs: &mut [f64],
    es: &mut [f64],
) -> Result<(), (usize, constitutive::SolidError)> {
    let n = ss.len();
    if n == 0 {
        return Ok(());
    }
    let at = |q: usize| q.min(n - 1);
    let mut lb = *l;
    for i in 0..3 {
        for j in 0..3 {
            for q in n..BATCH {
                lb[i][j][q] = l[i][j][n - 1];
            }
        }
    }
    let mut sb: [Sym3; BATCH] = std::array::from_fn(|q| ss[at(q)]);
    let mut hb: [PointHistory; BATCH] = std::array::from_fn(|q| hs[at(q)]);
    let mut fb: [Mat3; BATCH] = std::array::from_fn(|q| fs[at(q)]);
    let mut vb: [f64; BATCH] = std::array::from_fn(|q| vs[at(q)]);
    let mut eb: [f64; BATCH] = std::array::from_fn(|q| es[at(q)]);
    if track_f {
        update_batch_stress::<M, true>(
            model, rotation, dt, &lb, &mut sb, &mut hb, &mut fb, &mut vb, &mut eb,
        )
    } else {
        update_batch_stress::<M, false>(
            model, rotation, dt, &lb, &mut sb, &mut hb, &mut fb, &mut vb, &mut eb,
        )
    }
    .map_err(|(q, e)| (q.min(n - 1), e))?;
    ss.copy_from_slice(&sb[..n]);
    hs.copy_from_slice(&hb[..n]);
    fs.copy_from_slice(&fb[..n]);
    vs.copy_from_slice(&vb[..n]);
    es.copy_from_slice(&eb[..n]);
    Ok(())
}

/// [`update_batch_stress`] over a chunk of points with their velocity gradients `ls`,
/// batch by batch; on an error, the index in the chunk.
#[allow(clippy::too_many_arguments)]
pub(crate) fn update_chunk_stress<M: StressUpdate>(
    model: &M,
    rotation: FrameRotation,
    track_f: bool,
    dt: f64,
    ls: &[Mat3],
    ss: &mut [Sym3],
    hs: &mut [PointHistory],
    fs: &mut [Mat3],
    vs: &mut [f64],
    es: &mut [f64],
) -> Result<(), (usize, constitutive::SolidError)> {
    let mut b0 = 0;
    while b0 < ls.len() {
        let b1 = (b0 + BATCH).min(ls.len());
        let mut l: BatchMat = [[[0.0; BATCH]; 3]; 3];
        for q in b0..b1 {
            for i in 0..3 {
                for j in 0..3 {
                    l[i][j][q - b0] = ls[q][i][j];
                }
            }
        }
        update_slices_stress(
            model,
            rotation,
            track_f,
            dt,
            &l,
            &mut ss[b0..b1],
            &mut hs[b0..b1],
            &mut fs[b0..b1],
            &mut vs[b0..b1],
            &mut es[b0..b1],
        )
        .map_err(|(q, e)| (b0 + q, e))?;
        b0 = b1;
    }
    Ok(())
}

/// [`update_batch_stress`] for a full batch, [`update_partial_batch_stress`] otherwise.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn update_slices_stress<M: StressUpdate>(
    model: &M,
    rotation: FrameRotation,
    track_f: bool,
    dt: f64,
    l: &BatchMat,
    ss: &mut [Sym3],
    hs: &mut [PointHistory],
    fs: &mut [Mat3],
    vs: &mut [f64],
    es: &mut [f64],
) -> Result<(), (usize, constitutive::SolidError)> {
    if let (Ok(ss), Ok(hs), Ok(fs), Ok(vs), Ok(es)) = (
        <&mut [Sym3; BATCH]>::try_from(&mut *ss),
        <&mut [PointHistory; BATCH]>::try_from(&mut *hs),
        <&mut [Mat3; BATCH]>::try_from(&mut *fs),
        <&mut [f64; BATCH]>::try_from(&mut *vs),
        <&mut [f64; BATCH]>::try_from(&mut *es),
    ) {
        // (one compiled version each: a branch per point on `track_f` made the kernel
        // slower whichever way it went)
        return if track_f {
            update_batch_stress::<M, true>(model, rotation, dt, l, ss, hs, fs, vs, es)
        } else {
            update_batch_stress::<M, false>(model, rotation, dt, l, ss, hs, fs, vs, es)
        };
    }
    update_partial_batch_stress(model, rotation, track_f, dt, l, ss, hs, fs, vs, es)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material_response::IsotropicSolid;
    use crate::tensor3::IDENTITY;

    #[test]
    fn a_point_updates_alike_in_a_full_batch_a_partial_one_and_alone() {
        let model = IsotropicSolid::j2_linear(200e9, 0.3, 250e6, 2e9);
        let n = BATCH + 5;
        let ls: Vec<Mat3> = (0..n)
            .map(|p| {
                std::array::from_fn(|i| {
                    std::array::from_fn(|j| 2e3 * ((3 * i + j + 7 * p) as f64 * 0.61).sin())
                })
            })
            .collect();
        let start = |p: usize| -> (Sym3, PointHistory, Mat3, f64, f64) {
            (
                [1e8, -2e7 * p as f64, 3e7, 1e6, 0.0, -4e7],
                PointHistory::default(),
                IDENTITY,
                1e-9,
                0.0,
            )
        };
        for rotation in [FrameRotation::Dienes, FrameRotation::HughesWinget] {
            let (mut ss, mut hs, mut fs, mut vs, mut es): (Vec<_>, Vec<_>, Vec<_>, Vec<_>, Vec<_>) =
                (0..n).map(&start).fold(
                    (vec![], vec![], vec![], vec![], vec![]),
                    |mut a, (s, h, f, v, e)| {
                        a.0.push(s);
                        a.1.push(h);
                        a.2.push(f);
                        a.3.push(v);
                        a.4.push(e);
                        a
                    },
                );
            for _ in 0..10 {
                update_chunk_stress(
                    &model, rotation, true, 1e-6, &ls, &mut ss, &mut hs, &mut fs, &mut vs, &mut es,
                )
                .unwrap();
            }
            for p in 0..n {
                let (mut s, mut h, mut f, mut v, mut e) = start(p);
                for _ in 0..10 {
                    update_chunk_stress(
                        &model,
                        rotation,
                        true,
                        1e-6,
                        &ls[p..=p],
                        std::slice::from_mut(&mut s),
                        std::slice::from_mut(&mut h),
                        std::slice::from_mut(&mut f),
                        std::slice::from_mut(&mut v),
                        std::slice::from_mut(&mut e),
                    )
                    .unwrap();
                }
                assert_eq!(s.map(f64::to_bits), ss[p].map(f64::to_bits), "{p}");
                assert_eq!(h.plastic_strain.to_bits(), hs[p].plastic_strain.to_bits());
                assert_eq!(f, fs[p]);
                assert_eq!(
                    (v.to_bits(), e.to_bits()),
                    (vs[p].to_bits(), es[p].to_bits())
                );
            }
            assert!(hs.iter().any(|h| h.plastic_strain > 0.0));
        }
    }
}
