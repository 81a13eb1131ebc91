//! Runs a point kernel compiled for the widest vector instructions the processor offers
//! (AVX2 where present, detected at run time; the baseline x86-64 or other target
//! otherwise), through the `pulp` crate's safe dispatch.
//!
//! The kernels are written as plain loops over points; only the instructions the compiler
//! may use differ between the versions. No fused multiply-add is formed (Rust does not
//! contract `a * b + c`), so every version performs the same IEEE operations and the results
//! are the same bit for bit whichever version runs.
//!
//! Measured and left: letting the compiler contract every `a * b + c` of the crate into a
//! fused multiply-add (`-C llvm-args=-fp-contract=fast`: 411 of them in the gather's
//! kernel) left the benchmark's step where it was, 157.6 against 156.6 ns per point (`cargo
//! run --release -p mpm --example solid_step_phases 1 dienes usl 50 20`): the kernels are
//! bound by the loads, stores and shuffles around the arithmetic, not by the arithmetic.

/// A kernel handed to the dispatch; `call_mut` of an `FnMut` closure is the closure's own
/// body, so an `#[inline(always)]` closure is compiled inside the dispatched function.
struct Kernel<'a, F>(&'a mut F);

impl<R, F: FnMut() -> R> pulp::WithSimd for Kernel<'_, F> {
    type Output = R;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> R {
        (self.0)()
    }
}

/// Runs `kernel` compiled for the widest vector instructions available. Mark the closure
/// `#[inline(always)]` (and everything it calls in its hot loop), or it is compiled for the
/// baseline only.
#[inline(always)]
pub(crate) fn with_widest_vectors<R>(mut kernel: impl FnMut() -> R) -> R {
    pulp::Arch::new().dispatch(Kernel(&mut kernel))
}

/// Runs `kernel` compiled for the baseline instruction set only (to compare with
/// [`with_widest_vectors`]).
#[cfg(test)]
fn with_baseline_vectors<R>(mut kernel: impl FnMut() -> R) -> R {
    pulp::Simd::vectorize(pulp::Scalar::new(), Kernel(&mut kernel))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batch_stress_update::{BATCH, update_slices_stress};
    use crate::material_response::{IsotropicSolid, PointHistory};
    use crate::solid_body::FrameRotation;
    use crate::tensor3::{IDENTITY, Mat3, Sym3};

    #[test]
    fn the_widest_and_the_baseline_kernels_agree_bit_for_bit() {
        let model = IsotropicSolid::j2_linear(200e9, 0.3, 250e6, 2e9);
        let l = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                std::array::from_fn(|q| {
                    3e3 * ((i * 3 + j) as f64 * 0.37 + q as f64 * 0.11).sin() - 1e3
                })
            })
        });
        let run = |widest: bool| {
            let mut ss: Vec<Sym3> = (0..BATCH)
                .map(|q| [1e8, -2e7 * q as f64, 3e7, 1e6, 0.0, -4e7])
                .collect();
            let mut hs = vec![PointHistory::default(); BATCH];
            let mut fs: Vec<Mat3> = vec![IDENTITY; BATCH];
            let mut vs = vec![1e-9; BATCH];
            let mut es = vec![0.0; BATCH];
            for _ in 0..20 {
                let mut step = || {
                    update_slices_stress(
                        &model,
                        FrameRotation::Dienes,
                        true,
                        1e-6,
                        &l,
                        &mut ss,
                        &mut hs,
                        &mut fs,
                        &mut vs,
                        &mut es,
                    )
                };
                if widest {
                    with_widest_vectors(step).unwrap();
                } else {
                    with_baseline_vectors(&mut step).unwrap();
                }
            }
            assert!(hs.iter().any(|h| h.plastic_strain > 0.0));
            let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            (
                bits(ss.as_flattened()),
                bits(fs.as_flattened().as_flattened()),
                bits(&vs),
                bits(&es),
            )
        };
        assert_eq!(run(true), run(false));
    }
}
