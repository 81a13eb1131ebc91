//! The volume a solid's points carry across each cell face during a step, consistent with the
//! transfer that gives the solid its cell volumes (so that the fluids, which share a face with
//! what the solid leaves free, keep `sum theta = 1` exactly when everything translates).
//!
//! A point's share of cell `c` is a product of per-axis weights, `w_c(x) = prod_a w_a(x_a)`
//! (S1 or GIMP vertex weights with the per-axis share of each vertex, `1` on the domain's
//! boundary and on one-cell axes, `1/2` elsewhere; or the overlap of the point's domain with
//! the cell). Moving the point from `x` to `x' = x + dt u_p` changes it by
//!
//! `w(x') - w(x) = [w_x(x') - w_x(x)] w_y(y') w_z(z') + w_x(x) [w_y(y') - w_y(y)] w_z(z')
//!               + w_x(x) w_y(y) [w_z(z') - w_z(z)]`,
//!
//! and each bracket is the difference of the per-axis fluxes `W_f(x) - W_f(x')`, `W_f` the
//! point's weight on the cells below face `f`. The face fluxes below are those terms times the
//! point volume: their divergence is the change of the solid's cell volumes to round-off.
//!
//! The displacement is the points' actual motion over the step (the coupled step moves the
//! points before the Eulerian advection). Serial over the points in their order:
//! deterministic.

use crate::simulation::SolidToCells;
use grid::Grid;
use mpm::ShapeFunction;
use mpm::shape_functions::{gimp_axis, linear_axis};

/// Up to four cells along one axis from `first`, with their weights.
#[derive(Debug, Clone, Copy)]
struct AxisCells {
    first: isize,
    w: [f64; 4],
}

/// How points spread over cells.
#[derive(Debug, Clone, Copy)]
pub struct PointToCellRule {
    /// The vertex shape function, when points go to cells through the vertices.
    pub shape: ShapeFunction,
    /// Through the vertices (`ShapeFunctions`) or by the points' domains.
    pub transfer: SolidToCells,
    /// Half-width of a point's domain per axis, in cells (`1 / (2 n)` for n points per cell).
    pub half_width: [f64; 3],
}

fn vertex_share(v: isize, cells: usize) -> f64 {
    if cells == 1 || v == 0 || v == cells as isize {
        1.0
    } else {
        0.5
    }
}

/// Cell weights along one axis at reduced coordinate `xi` (cells), or `None` outside.
fn axis_cells(rule: &PointToCellRule, a: usize, xi: f64, cells: usize) -> Option<AxisCells> {
    let mut out = AxisCells {
        first: 0,
        w: [0.0; 4],
    };
    if cells == 1 {
        // One cell across: everything is in it (every rule).
        if !(xi > -1e-12 && xi < 1.0 + 1e-12) {
            return None;
        }
        out.w[0] = 1.0;
        return Some(out);
    }
    if rule.transfer == SolidToCells::PointDomains {
        let l = rule.half_width[a];
        let (s0, s1) = (xi - l, xi + l);
        if !(s0 >= -1e-12 && s1 <= cells as f64 + 1e-12) {
            return None;
        }
        let c0 = (s0.max(0.0).floor() as usize).min(cells - 1);
        out.first = c0 as isize;
        let cum = |f: f64| ((f - s0) / (s1 - s0)).clamp(0.0, 1.0);
        for k in 0..2 {
            let c = (c0 + k) as f64;
            out.w[k] = cum(c + 1.0) - cum(c);
        }
        return Some(out);
    }
    // Through the vertices: vertex v feeds cells v - 1 and v with its share.
    let (first_vertex, weights): (isize, Vec<f64>) = match rule.shape {
        ShapeFunction::Linear => {
            let f = linear_axis(xi, cells, 1.0)?;
            (f.first, f.w.to_vec())
        }
        ShapeFunction::Gimp => {
            let f = gimp_axis(xi, cells, 1.0, rule.half_width[a])?;
            (f.first, f.w.to_vec())
        }
    };
    out.first = first_vertex - 1;
    for (t, &nw) in weights.iter().enumerate() {
        let v = first_vertex + t as isize;
        if nw == 0.0 || v < 0 || v > cells as isize {
            continue;
        }
        let s = vertex_share(v, cells);
        for c in [v - 1, v] {
            if c >= 0 && c < cells as isize {
                out.w[(c - out.first) as usize] += s * nw;
            }
        }
    }
    Some(out)
}

/// The point's weight on the cells below face `f` (`W_f`).
fn below(ac: &AxisCells, f: isize) -> f64 {
    let mut s = 0.0;
    for (k, w) in ac.w.iter().enumerate() {
        if ac.first + (k as isize) < f {
            s += w;
        }
    }
    s
}

/// Adds the face volume fluxes of the points (volume `volume[p]`, moving from `from[p]` to
/// `to[p]`) to `out` (per axis, ice's face order; inactive axes untouched). Returns the first
/// point whose start or end position is outside the grid.
pub fn add_face_volume_fluxes(
    grid: &Grid,
    rule: &PointToCellRule,
    volume: &[f64],
    from: &[[f64; 3]],
    to: &[[f64; 3]],
    out: &mut [Vec<f64>; 3],
) -> Result<(), usize> {
    let n = grid.cells();
    let lo = grid.lower();
    let ih = grid.inv_spacing();
    let fdim: [[usize; 3]; 3] = std::array::from_fn(|a| {
        let mut d = n;
        d[a] += 1;
        d
    });
    for a in 0..3 {
        let nf = if n[a] > 1 {
            fdim[a][0] * fdim[a][1] * fdim[a][2]
        } else {
            0
        };
        if out[a].len() != nf {
            out[a] = vec![0.0; nf];
        }
    }
    for p in 0..volume.len() {
        let (x, y) = (from[p], to[p]);
        let mut old = [AxisCells {
            first: 0,
            w: [0.0; 4],
        }; 3];
        let mut new = old;
        for a in 0..3 {
            old[a] = axis_cells(rule, a, (x[a] - lo[a]) * ih[a], n[a]).ok_or(p)?;
            new[a] = axis_cells(rule, a, (y[a] - lo[a]) * ih[a], n[a]).ok_or(p)?;
        }
        for a in 0..3 {
            if n[a] == 1 {
                continue;
            }
            // Weights of the other two axes: old below a, new above a.
            let (b, c) = ((a + 1) % 3, (a + 2) % 3);
            let (b, c) = (b.min(c), b.max(c));
            let wb = if b < a { &old[b] } else { &new[b] };
            let wc = if c < a { &old[c] } else { &new[c] };
            let f_lo = old[a].first.min(new[a].first).max(0);
            let f_hi = (old[a].first.max(new[a].first) + 4).min(n[a] as isize);
            for f in f_lo..=f_hi {
                let df = volume[p] * (below(&old[a], f) - below(&new[a], f));
                if df == 0.0 {
                    continue;
                }
                for (kb, &w1) in wb.w.iter().enumerate() {
                    let ib = wb.first + kb as isize;
                    if w1 == 0.0 || ib < 0 || ib >= n[b] as isize {
                        continue;
                    }
                    for (kc, &w2) in wc.w.iter().enumerate() {
                        let ic = wc.first + kc as isize;
                        if w2 == 0.0 || ic < 0 || ic >= n[c] as isize {
                            continue;
                        }
                        let mut ijk = [0usize; 3];
                        ijk[a] = f as usize;
                        ijk[b] = ib as usize;
                        ijk[c] = ic as usize;
                        let d = fdim[a];
                        out[a][ijk[0] + d[0] * (ijk[1] + d[1] * ijk[2])] += df * w1 * w2;
                    }
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cell volumes of points under the rule (the same weights).
    fn cell_volumes(grid: &Grid, rule: &PointToCellRule, v: &[f64], x: &[[f64; 3]]) -> Vec<f64> {
        let n = grid.cells();
        let (lo, ih) = (grid.lower(), grid.inv_spacing());
        let mut out = vec![0.0; grid.num_cells()];
        for p in 0..v.len() {
            let ac: Vec<AxisCells> = (0..3)
                .map(|a| axis_cells(rule, a, (x[p][a] - lo[a]) * ih[a], n[a]).unwrap())
                .collect();
            for (i, wi) in ac[0].w.iter().enumerate() {
                for (j, wj) in ac[1].w.iter().enumerate() {
                    for (k, wk) in ac[2].w.iter().enumerate() {
                        let c = [
                            ac[0].first + i as isize,
                            ac[1].first + j as isize,
                            ac[2].first + k as isize,
                        ];
                        if (0..3).all(|a| c[a] >= 0 && c[a] < n[a] as isize) && wi * wj * wk != 0.0
                        {
                            out[c[0] as usize + n[0] * (c[1] as usize + n[1] * c[2] as usize)] +=
                                v[p] * wi * wj * wk;
                        }
                    }
                }
            }
        }
        out
    }

    /// The divergence of the face fluxes is the change of the cell volumes, for random moves
    /// of random points near edges and boundaries, for every rule, in 1D, 2D and 3D.
    #[test]
    fn face_fluxes_balance_the_change_of_cell_volumes() {
        let mut seed: u64 = 0x2545_F491_4F6C_DD1D;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for cells in [[7, 1, 1], [6, 5, 1], [5, 4, 6]] {
            let grid = Grid::new([0.0; 3], [1.0, 0.8, 1.2], cells).unwrap();
            for (shape, transfer) in [
                (ShapeFunction::Linear, SolidToCells::ShapeFunctions),
                (ShapeFunction::Gimp, SolidToCells::ShapeFunctions),
                (ShapeFunction::Linear, SolidToCells::PointDomains),
            ] {
                let rule = PointToCellRule {
                    shape,
                    transfer,
                    half_width: [0.25; 3],
                };
                let h = grid.spacing();
                let (mut v, mut x, mut u): (Vec<f64>, Vec<[f64; 3]>, Vec<[f64; 3]>) =
                    (Vec::new(), Vec::new(), Vec::new());
                for _ in 0..300 {
                    // keep GIMP and point domains inside: a margin of one cell
                    let pos: [f64; 3] = std::array::from_fn(|a| {
                        if cells[a] == 1 {
                            rnd() * h[a]
                        } else {
                            h[a] * (1.0 + rnd() * (cells[a] as f64 - 2.0))
                        }
                    });
                    v.push(0.5 + rnd());
                    x.push(pos);
                    u.push(std::array::from_fn(|a| {
                        if cells[a] == 1 {
                            0.0
                        } else {
                            (rnd() - 0.5) * 0.6 * h[a]
                        }
                    }));
                }
                let y: Vec<[f64; 3]> = x
                    .iter()
                    .zip(&u)
                    .map(|(x, u)| std::array::from_fn(|a| x[a] + u[a]))
                    .collect();
                let mut flux: [Vec<f64>; 3] = Default::default();
                add_face_volume_fluxes(&grid, &rule, &v, &x, &y, &mut flux).unwrap();
                let before = cell_volumes(&grid, &rule, &v, &x);
                let after = cell_volumes(&grid, &rule, &v, &y);
                let n = cells;
                for kk in 0..n[2] {
                    for j in 0..n[1] {
                        for i in 0..n[0] {
                            let c = i + n[0] * (j + n[1] * kk);
                            let mut net = 0.0;
                            for a in 0..3 {
                                if n[a] == 1 {
                                    continue;
                                }
                                let mut d = n;
                                d[a] += 1;
                                let mut ijk = [i, j, kk];
                                let lo_f = ijk[0] + d[0] * (ijk[1] + d[1] * ijk[2]);
                                ijk[a] += 1;
                                let hi_f = ijk[0] + d[0] * (ijk[1] + d[1] * ijk[2]);
                                net += flux[a][lo_f] - flux[a][hi_f];
                            }
                            let change = after[c] - before[c];
                            assert!(
                                (net - change).abs() < 1e-12 * v.iter().sum::<f64>(),
                                "{cells:?} {shape:?} {transfer:?} cell {c}: fluxes {net} vs change {change}"
                            );
                        }
                    }
                }
            }
        }
    }
}
