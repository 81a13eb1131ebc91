//! Verification 7: Toro's explosion test in 3D (a spherical Sod problem) on an octant with
//! three symmetry planes, against the 1D spherical solution of the same solver (x as the
//! radius, geometric source from the r^2 face areas), and symmetric under axis permutation.
mod common;
use common::*;
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{
    CellInit, FluidMaterial, Geometry, IceConfig, IceSolver, MaterialInit, PressureFormulation,
};

const R0: f64 = 0.4;
const T_END: f64 = 0.2;

fn init(r: f64) -> CellInit {
    let (rho, p) = if r < R0 { (1.0, 1.0) } else { (0.125, 0.1) };
    CellInit {
        pressure: p,
        materials: vec![MaterialInit {
            volume_fraction: 1.0,
            density: rho,
            velocity: [0.0; 3],
        }],
    }
}

/// 1D spherical reference on [0, 1.8] with `n` cells: (cell centres, densities).
fn radial_reference(n: usize) -> (Vec<f64>, Vec<f64>) {
    let grid = Grid::new([0.0; 3], [1.8, 1.0, 1.0], [n, 1, 1]).unwrap();
    let mut b = Boundaries::uniform(BoundaryKind::Outflow);
    b.lower[0] = BoundaryKind::Symmetry;
    let cfg = IceConfig {
        geometry: Geometry::Spherical,
        ..config_second()
    };
    let mut s = IceSolver::new(&grid, b, vec![FluidMaterial::new("gas", ideal(1.4))], cfg).unwrap();
    s.initialize(|x| init(x[0])).unwrap();
    s.run_until(T_END).unwrap();
    let r = (0..n).map(|c| s.layout().center(c)[0]).collect();
    let rho = (0..n).map(|c| s.density(c)).collect();
    (r, rho)
}

fn interpolate(r: &[f64], q: &[f64], x: f64) -> f64 {
    let dr = r[1] - r[0];
    let t = ((x - r[0]) / dr).clamp(0.0, (r.len() - 1) as f64 - 1e-12);
    let i = t.floor() as usize;
    let w = t - i as f64;
    q[i] * (1.0 - w) + q[(i + 1).min(r.len() - 1)] * w
}

/// Runs the octant; returns (L1 density difference to the radial reference over r < 0.95,
/// normalised by that volume; largest relative asymmetry under axis permutations).
fn octant(n: usize, reference: &(Vec<f64>, Vec<f64>), config: IceConfig) -> (f64, f64) {
    let grid = Grid::new([0.0; 3], [1.0; 3], [n; 3]).unwrap();
    let b = Boundaries {
        lower: [BoundaryKind::Symmetry; 3],
        upper: [BoundaryKind::Outflow; 3],
    };
    let mut s = IceSolver::new(
        &grid,
        b,
        vec![FluidMaterial::new("gas", ideal(1.4))],
        config,
    )
    .unwrap();
    s.initialize(|x| init((x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt()))
        .unwrap();
    s.run_until(T_END).unwrap();
    let lay = s.layout().clone();
    let (mut l1, mut vol) = (0.0, 0.0);
    let mut asym = 0.0f64;
    for c in 0..lay.num_cells() {
        let x = lay.center(c);
        let r = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
        let rho = s.density(c);
        if r < 0.95 {
            l1 += (rho - interpolate(&reference.0, &reference.1, r)).abs() * lay.volume(c);
            vol += lay.volume(c);
        }
        let [i, j, k] = lay.coords(c);
        for p in [[j, i, k], [k, j, i], [i, k, j], [j, k, i]] {
            let other = s.density(lay.index(p));
            asym = asym.max(((rho - other) / rho).abs());
        }
    }
    (l1 / vol, asym)
}

#[test]
fn spherical_explosion_octant_matches_radial_reference() {
    let reference = radial_reference(1200);
    let (l1, asym) = octant(20, &reference, config_second());
    println!(
        "verify: ice spherical explosion octant 20^3 explicit: L1(rho) vs 1D radial = {l1:.3e}, axis-permutation asymmetry {asym:.1e}"
    );
    assert!(
        asym < 1e-12,
        "not symmetric under axis permutation: {asym:e}"
    );
    assert!(l1 < 0.03, "L1 vs radial reference {l1}");
}

fn implicit() -> IceConfig {
    IceConfig {
        pressure: PressureFormulation::implicit(),
        ..config_second()
    }
}

/// Implicit at its advective step: the same symmetry bound (the multigrid preconditioner's
/// red-black colouring and 2 x 2 x 2 aggregates are invariant under a permutation of the
/// axes, so the solve is symmetric up to round-off) and the same L1 bound against the
/// explicit 1D radial reference.
#[test]
fn spherical_explosion_octant_implicit() {
    let reference = radial_reference(1200);
    let (l1, asym) = octant(20, &reference, implicit());
    println!(
        "verify: ice spherical explosion octant 20^3 implicit: L1(rho) vs 1D radial = {l1:.3e}, axis-permutation asymmetry {asym:.1e}"
    );
    assert!(
        asym < 1e-12,
        "not symmetric under axis permutation: {asym:e}"
    );
    assert!(l1 < 0.03, "L1 vs radial reference {l1}");
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_spherical_explosion() {
    let reference = radial_reference(3600);
    for (config, label) in [(config_second(), "explicit"), (implicit(), "implicit")] {
        let mut last = f64::INFINITY;
        for n in [32, 64] {
            let (l1, asym) = octant(n, &reference, config.clone());
            println!(
                "verify: ice spherical explosion octant {n}^3 {label}: L1(rho) vs 1D radial = {l1:.3e}, axis-permutation asymmetry {asym:.1e}"
            );
            assert!(asym < 1e-12 && l1 < last);
            last = l1;
        }
        assert!(last < 0.012, "{label}: L1 at 64^3 = {last}");
    }
}
