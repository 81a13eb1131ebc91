//! The solid-only benchmark's body: a copper block under slow compression (the
//! `coupled_step` benchmark and the `single_stage_overhead` example).

/// A 20^3-cell copper block (J2 plasticity, 2^3 points per cell) centred in `grid`, under a
/// uniaxial compression at 10 /s (slow enough that the thousands of steps a benchmark takes
/// leave the block nearly as it was: each benchmark starts from the same state).
pub fn compressed_copper_block(grid: &grid::Grid) -> mpm::SolidBody<constitutive::SolidModel> {
    use mpm::shape_functions::Lattice;
    use mpm::{DomainFaces, SolidBody, SolidPoints, SolidSettings, VertexConstraints};
    let copper = constitutive::SolidModel::j2(117e9, 0.35, 70e6, 100e6).unwrap();
    let (lo, hi) = (0.05, 0.25);
    let pts = SolidPoints::fill_box(
        &Lattice::new(grid),
        [lo; 3],
        [hi; 3],
        [2, 2, 2],
        8930.0,
        |_| true,
        |x| [-10.0 * (x[0] - 0.15), 0.0, 0.0],
    )
    .unwrap();
    assert_eq!(pts.len(), 64_000);
    SolidBody::new(
        grid,
        pts,
        copper,
        8930.0,
        SolidSettings::default(),
        VertexConstraints::from_faces(grid, &DomainFaces::free()),
    )
    .unwrap()
}
