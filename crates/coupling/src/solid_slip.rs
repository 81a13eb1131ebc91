//! Free slip of the fluids along solid surfaces (an option of the infinite exchange).
//!
//! The seed's infinite exchange locks every material of a cell to one velocity. Where a
//! solid's S1 footprint reaches a cell (about one cell beyond its surface), the fluid there
//! is then carried at the solid's velocity in every component: a body moving through a
//! liquid drags the liquid of its whole footprint along and piles up what it meets (a
//! snowplow), so a projectile of a few cells' radius decelerates an order of magnitude
//! faster than its drag coefficient says. Free slip is the inviscid wall condition: the
//! fluid and the solid share only the velocity component along the solid's surface normal
//! (no interpenetration), and the fluid keeps its tangential velocity
//! ([`ice::LagrangianMaterial::slip_normal`]).
//!
//! The normal of a cell is `-grad theta / |grad theta|` of the solid's volume fraction
//! `theta` (central differences, the boundary cell's own value beyond the domain faces,
//! which is the ghost rule of every boundary kind for scalars). Where the body has no
//! surface — `|grad theta| dx < 0.05 theta`, the interior of a body — the solid stays
//! locked to the fluid traces in every component. `ice` applies the normals (its
//! `momentum_exchange`): a cell shares the normal velocity in full where the solid's spread
//! volume fraction is one half or more (the S1 spread puts the sharp surface at one half),
//! not at all below one quarter (a cell wholly outside the sharp surface), linearly
//! between; only liquids slip (fluids of at least 1% of the solid's density): a gas stays
//! locked, since it carries too little momentum to matter and the near-vacuum gas of a
//! cavity, free to slip, runs away under its own pressure gradient; and a fluid trace (below
//! 1e-3 of the cell) in a cell a body fills stays locked to the body.
//!
//! Measured (`coupling/tests/projectile_into_water.rs`, a steel cylinder at 600 m/s into
//! water, no plate): the fitted drag coefficient is 5.35 (radius/dx 1.9) and 4.04 (2.9)
//! locked; with slip 0.806 and 0.808 (radius/dx 1.9 and 2.9, an 18 cm wide tank, fitted
//! over 4 to 12 cm of path), against 0.82 for a flat disc cavitator.

use grid::Grid;

/// The slip normals of one solid material from its cell `volume`s (zero where the
/// material is absent or locked); `out` is resized to one per cell.
pub fn solid_slip_normals(grid: &Grid, volume: &[f64], out: &mut Vec<[f64; 3]>) {
    let n = grid.cells();
    let h = grid.spacing();
    let vc = grid.cell_volume();
    out.clear();
    out.resize(volume.len(), [0.0; 3]);
    let theta = |i: usize, j: usize, k: usize| volume[i + n[0] * (j + n[1] * k)] / vc;
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let c = i + n[0] * (j + n[1] * k);
                if volume[c].is_nan() || volume[c] <= 0.0 {
                    continue;
                }
                let t = theta(i, j, k);
                let ijk = [i, j, k];
                let mut g = [0.0; 3];
                for a in 0..3 {
                    if n[a] < 2 {
                        continue;
                    }
                    let at = |d: usize| {
                        let mut q = ijk;
                        q[a] = d;
                        theta(q[0], q[1], q[2])
                    };
                    let lo = if ijk[a] > 0 { at(ijk[a] - 1) } else { t };
                    let hi = if ijk[a] + 1 < n[a] { at(ijk[a] + 1) } else { t };
                    g[a] = (hi - lo) / (2.0 * h[a]);
                }
                let len = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
                let dx = h[0].min(h[1]).min(h[2]);
                if len * dx >= 0.05 * t && len > 0.0 {
                    out[c] = [-g[0] / len, -g[1] / len, -g[2] / len];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slab_has_its_face_normal_at_its_edge_and_none_inside() {
        // theta = 1 for x < 4 cells, 0.5 in cell 4, 0 beyond: outward normal +x at the edge
        let grid = Grid::new([0.0; 3], [1.0, 0.5, 0.5], [10, 5, 5]).unwrap();
        let vc = grid.cell_volume();
        let mut vol = vec![0.0; grid.num_cells()];
        for k in 0..5 {
            for j in 0..5 {
                for i in 0..5 {
                    vol[i + 10 * (j + 5 * k)] = if i < 4 { vc } else { 0.5 * vc };
                }
            }
        }
        let mut out = Vec::new();
        solid_slip_normals(&grid, &vol, &mut out);
        let at = |i: usize| out[i + 10 * (2 + 5 * 2)];
        assert_eq!(at(1), [0.0; 3]);
        assert_eq!(at(4), [1.0, 0.0, 0.0]);
        assert_eq!(at(3), [1.0, 0.0, 0.0]);
        assert_eq!(at(6), [0.0; 3]);
    }
}
