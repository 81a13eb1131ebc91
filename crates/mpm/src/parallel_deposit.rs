//! Deterministic, race-free parallel point-to-vertex transfer.
//!
//! The grid is cut into slabs of `SLAB_WIDTH` cells along one axis (chosen from the grid
//! alone, never from the thread count). Every step the points are binned into the slab of
//! their cell by a stable counting sort; each slab accumulates its points, in their storage
//! order, into a private buffer holding its vertex layers plus a halo on each side (none
//! for S1, one layer for GIMP's 3-vertex support); the buffers are then merged per vertex in
//! increasing slab order. Every sum is therefore formed in the same order whatever the
//! number of threads, and results are identical bit for bit with 1 or N threads. The S1
//! transfer into vertex-pair records ([`SlabPartition::deposit_pairs`]) narrows each slab's
//! buffer to the box of vertices its points reach (found while binning), so that clearing
//! and merging cost in proportion to the occupied part of the grid, not to all of it.

use rayon::prelude::*;

use crate::shape_functions::{Lattice, VertexMap};
use crate::tensor3::Vec3;

/// Cells per slab along the slab axis.
pub const SLAB_WIDTH: usize = 4;

/// Points per block of the binning pass.
const BIN_BLOCK: usize = 8192;

/// Something summed at the vertices.
pub trait Accumulator: Copy + Default + Send + Sync {
    /// `self += other`.
    fn accumulate(&mut self, other: &Self);
}

/// The binning of points into slabs.
#[derive(Debug, Clone)]
pub struct SlabPartition {
    axis: usize,
    halo: usize,
    nv: [usize; 3],
    n_slabs: usize,
    order: Vec<u32>,
    start: Vec<usize>,
    slab_of: Vec<u32>,
    /// Per slab, the inclusive vertex range per axis that its binned points reach (their
    /// cells, widened by the halo; `[1, 0]`, empty, on every axis for a slab without
    /// points): the extent of the slab's buffer in [`SlabPartition::deposit_pairs`].
    reach: Vec<[[usize; 2]; 3]>,
}

impl SlabPartition {
    /// The partition of a grid (no points binned yet) with one halo layer on each side of
    /// a slab (enough for GIMP's 3-vertex support).
    pub fn new(lat: &Lattice) -> SlabPartition {
        SlabPartition::with_halo(lat, 1)
    }

    /// The partition with `halo` vertex layers beyond a slab's own on each side: 0 suffices
    /// for S1 (a point's vertices are those of its cell), 1 for GIMP.
    pub fn with_halo(lat: &Lattice, halo: usize) -> SlabPartition {
        let axis = if lat.cells[2] >= 2 * SLAB_WIDTH {
            2
        } else if lat.cells[1] >= 2 * SLAB_WIDTH {
            1
        } else {
            0
        };
        let n_slabs = lat.cells[axis].div_ceil(SLAB_WIDTH).max(1);
        SlabPartition {
            axis,
            halo,
            nv: lat.nv,
            n_slabs,
            order: Vec::new(),
            start: vec![0; n_slabs + 1],
            slab_of: Vec::new(),
            reach: vec![[[1, 0]; 3]; n_slabs],
        }
    }

    /// Number of slabs.
    pub fn num_slabs(&self) -> usize {
        self.n_slabs
    }

    /// Halo layers on each side of a slab.
    pub fn halo(&self) -> usize {
        self.halo
    }

    /// Inclusive vertex-layer range of slab `s` along the slab axis (with halo).
    fn layers(&self, s: usize) -> (usize, usize) {
        let lo = (s * SLAB_WIDTH).saturating_sub(self.halo);
        let hi = ((s + 1) * SLAB_WIDTH + self.halo).min(self.nv[self.axis] - 1);
        (lo, hi)
    }

    fn local_dims(&self, s: usize) -> [usize; 3] {
        let (lo, hi) = self.layers(s);
        let mut d = self.nv;
        d[self.axis] = hi - lo + 1;
        d
    }

    /// Length of slab `s`'s buffer.
    pub fn buffer_len(&self, s: usize) -> usize {
        self.local_dims(s).iter().product()
    }

    /// The vertex map of slab `s`'s buffer.
    pub fn map(&self, s: usize) -> VertexMap {
        let d = self.local_dims(s);
        let stride = [1, d[0], d[0] * d[1]];
        let (lo, _) = self.layers(s);
        VertexMap {
            offset: -((lo * stride[self.axis]) as isize),
            stride,
        }
    }

    /// The points of slab `s`, in storage order.
    pub fn points(&self, s: usize) -> &[u32] {
        &self.order[self.start[s]..self.start[s + 1]]
    }

    /// Bin `positions` (points outside the grid go to the nearest slab; the kernels skip
    /// them).
    pub fn bin(&mut self, lat: &Lattice, positions: &[Vec3]) {
        let a = self.axis;
        let n = positions.len();
        self.slab_of.resize(n, 0);
        let last = self.n_slabs - 1;
        let cells = lat.cells.map(|c| c as u32);
        // per block of points, the cell range per axis of each slab's points (cells clamped
        // to the grid: a point outside it is skipped by the kernels); min and max, so the
        // result does not depend on the blocks
        let blocks: Vec<Vec<[[u32; 2]; 3]>> = self
            .slab_of
            .par_chunks_mut(BIN_BLOCK)
            .zip(positions.par_chunks(BIN_BLOCK))
            .map(|(ss, xs)| {
                let mut reach = vec![[[u32::MAX, 0]; 3]; self.n_slabs];
                // the range of the coordinates of the current run of points of one slab, in
                // registers (the reduced coordinate `(x - lower) / h`, rounded, and the cell,
                // floor clamped to the grid, are monotone in the coordinate: the cell range
                // is that of the coordinate range, the same numbers as from each point's own)
                let reduced = |d: usize, x: f64| (x - lat.lower[d]) * lat.inv_h[d];
                let cell = |d: usize, r: f64| {
                    if r > 0.0 {
                        (r as u32).min(cells[d] - 1)
                    } else {
                        0
                    }
                };
                let mut run = usize::MAX;
                let mut lo = [f64::INFINITY; 3];
                let mut hi = [f64::NEG_INFINITY; 3];
                let mut close = |run: usize, lo: &[f64; 3], hi: &[f64; 3]| {
                    if let Some(b) = reach.get_mut(run) {
                        for d in 0..3 {
                            b[d][0] = b[d][0].min(cell(d, reduced(d, lo[d])));
                            b[d][1] = b[d][1].max(cell(d, reduced(d, hi[d])));
                        }
                    }
                };
                for (s, x) in ss.iter_mut().zip(xs) {
                    let slab = (cell(a, reduced(a, x[a])) as usize / SLAB_WIDTH).min(last);
                    *s = slab as u32;
                    if slab != run {
                        close(run, &lo, &hi);
                        run = slab;
                        lo = [f64::INFINITY; 3];
                        hi = [f64::NEG_INFINITY; 3];
                    }
                    // (a comparison each, one instruction: a NaN coordinate is skipped as
                    // `f64::min` would skip it, without its NaN handling)
                    for d in 0..3 {
                        lo[d] = if x[d] < lo[d] { x[d] } else { lo[d] };
                        hi[d] = if x[d] > hi[d] { x[d] } else { hi[d] };
                    }
                }
                close(run, &lo, &hi);
                reach
            })
            .collect();
        for s in 0..self.n_slabs {
            let mut lo = [u32::MAX; 3];
            let mut hi = [0u32; 3];
            for b in &blocks {
                for d in 0..3 {
                    lo[d] = lo[d].min(b[s][d][0]);
                    hi[d] = hi[d].max(b[s][d][1]);
                }
            }
            self.reach[s] = if lo[0] > hi[0] {
                [[1, 0]; 3]
            } else {
                std::array::from_fn(|d| {
                    [
                        (lo[d] as usize).saturating_sub(self.halo),
                        (hi[d] as usize + 1 + self.halo).min(self.nv[d] - 1),
                    ]
                })
            };
        }
        // a stable counting sort, by runs of consecutive points of one slab (the points are
        // mostly in cell order: long runs, and no counter round trip through memory per
        // point)
        let runs = |f: &mut dyn FnMut(usize, usize, usize)| {
            let mut p0 = 0;
            while p0 < n {
                let s = self.slab_of[p0];
                let len = self.slab_of[p0..].iter().take_while(|&&t| t == s).count();
                f(s as usize, p0, len);
                p0 += len;
            }
        };
        let mut counts = vec![0usize; self.n_slabs + 1];
        runs(&mut |s, _, len| counts[s + 1] += len);
        for s in 0..self.n_slabs {
            counts[s + 1] += counts[s];
        }
        self.start.clone_from(&counts);
        let mut order = std::mem::take(&mut self.order);
        order.resize(n, 0);
        let mut next = counts;
        runs(&mut |s, p0, len| {
            let slot = next[s];
            for (o, p) in order[slot..slot + len].iter_mut().zip(p0..) {
                *o = p as u32;
            }
            next[s] += len;
        });
        self.order = order;
    }

    /// Runs `kernel(point, map, buffer)` for every point of every slab (slabs in parallel,
    /// points of a slab in order) into `buffers`, then merges the buffers into `out`
    /// (overwritten) in increasing slab order.
    pub fn deposit<T, K>(&self, buffers: &mut Vec<Vec<T>>, out: &mut [T], kernel: K)
    where
        T: Accumulator,
        K: Fn(usize, &VertexMap, &mut [T]) + Sync,
    {
        buffers.resize_with(self.n_slabs, Vec::new);
        buffers.par_iter_mut().enumerate().for_each(|(s, buf)| {
            buf.clear();
            buf.resize(self.buffer_len(s), T::default());
            let map = self.map(s);
            for &p in self.points(s) {
                kernel(p as usize, &map, buf);
            }
        });
        let nv = self.nv;
        let axis = self.axis;
        // the slabs holding each vertex layer along the slab axis, in increasing order
        let holders: Vec<Vec<(usize, VertexMap)>> = (0..nv[axis])
            .map(|a| {
                (0..self.n_slabs)
                    .filter(|&s| {
                        let (lo, hi) = self.layers(s);
                        lo <= a && a <= hi
                    })
                    .map(|s| (s, self.map(s)))
                    .collect()
            })
            .collect();
        let bufs: &Vec<Vec<T>> = buffers;
        let plane = nv[0] * nv[1];
        out.par_chunks_mut(plane)
            .enumerate()
            .for_each(|(k, plane_out)| {
                for (j, row) in plane_out.chunks_mut(nv[0]).enumerate() {
                    for slot in row.iter_mut() {
                        *slot = T::default();
                    }
                    if axis == 0 {
                        for (i, slot) in row.iter_mut().enumerate() {
                            for (s, map) in &holders[i] {
                                slot.accumulate(&bufs[*s][map.index(i, j, k)]);
                            }
                        }
                    } else {
                        let a = if axis == 1 { j } else { k };
                        for (s, map) in &holders[a] {
                            let first = map.index(0, j, k);
                            let src = &bufs[*s][first..first + nv[0]];
                            for (slot, b) in row.iter_mut().zip(src) {
                                slot.accumulate(b);
                            }
                        }
                    }
                }
            });
    }
}

/// A record of `NF` scalar fields for a vertex and its `+x` neighbour: `[f][0]` belongs to the
/// vertex, `[f][1]` to the neighbour. A point adds to the two vertices of a row of its
/// cell with packed arithmetic in one record.
pub type PairRecord<const NF: usize> = [[f64; 2]; NF];

impl SlabPartition {
    /// The vertex map of slab `s`'s buffer in [`SlabPartition::deposit_pairs`]: the box of
    /// vertices its binned points reach.
    fn reach_map(&self, s: usize) -> VertexMap {
        let r = &self.reach[s];
        let d: [usize; 3] = std::array::from_fn(|a| (r[a][1] + 1).saturating_sub(r[a][0]));
        let stride = [1, d[0], d[0] * d[1]];
        VertexMap {
            offset: -((r[0][0] * stride[0] + r[1][0] * stride[1] + r[2][0] * stride[2]) as isize),
            stride,
        }
    }

    /// Length of slab `s`'s buffer in [`SlabPartition::deposit_pairs`].
    fn reach_len(&self, s: usize) -> usize {
        let r = &self.reach[s];
        (0..3)
            .map(|a| (r[a][1] + 1).saturating_sub(r[a][0]))
            .product()
    }

    /// As [`SlabPartition::deposit`] for `NF` scalar fields in [`PairRecord`]s: the kernel
    /// adds a row's two vertices into the record of the first. A slab's buffer spans only
    /// the box of vertices its points reach (see [`SlabPartition::bin`]), so the kernel may
    /// touch only the vertices of the cells of the points as binned (and their halo). The
    /// merge forms each vertex's sum as, for each holding slab in increasing order, its own
    /// part of its record plus the neighbour part of the record of the vertex before it
    /// along x (a fixed order whatever the thread count; the records outside a slab's box,
    /// all zero, are skipped), and calls `store(vertex sums, &mut out[v], &mut also[v])` for
    /// every vertex `v` (the outputs are overwritten; `also`, one per vertex as `out`, is a
    /// second output formed from the same sums: `()`s if unused).
    pub fn deposit_pairs<const NF: usize, O, P, K, S>(
        &self,
        buffers: &mut Vec<Vec<PairRecord<NF>>>,
        out: &mut [O],
        also: &mut [P],
        kernel: K,
        store: S,
    ) where
        O: Send,
        P: Send,
        K: Fn(usize, &VertexMap, &mut [PairRecord<NF>]) + Sync,
        S: Fn(&[f64; NF], &mut O, &mut P) + Sync,
    {
        buffers.resize_with(self.n_slabs, Vec::new);
        buffers.par_iter_mut().enumerate().for_each(|(s, buf)| {
            buf.clear();
            buf.resize(self.reach_len(s), [[0.0; 2]; NF]);
            let map = self.reach_map(s);
            for &p in self.points(s) {
                kernel(p as usize, &map, buf);
            }
        });
        let nv = self.nv;
        let axis = self.axis;
        let holders: Vec<Vec<(usize, VertexMap)>> = (0..nv[axis])
            .map(|a| {
                (0..self.n_slabs)
                    .filter(|&s| {
                        let (lo, hi) = self.layers(s);
                        lo <= a && a <= hi && self.reach[s][0][0] <= self.reach[s][0][1]
                    })
                    .map(|s| (s, self.reach_map(s)))
                    .collect()
            })
            .collect();
        let bufs: &Vec<Vec<PairRecord<NF>>> = buffers;
        let plane = nv[0] * nv[1];
        let inside = |s: usize, i: usize, j: usize, k: usize| {
            let r = &self.reach[s];
            r[0][0] <= i
                && i <= r[0][1]
                && r[1][0] <= j
                && j <= r[1][1]
                && r[2][0] <= k
                && k <= r[2][1]
        };
        out.par_chunks_mut(plane)
            .zip(also.par_chunks_mut(plane))
            .enumerate()
            .for_each(|(k, (plane_out, plane_also))| {
                let mut row = vec![[0.0; NF]; nv[0]];
                for (j, row_out) in plane_out.chunks_mut(nv[0]).enumerate() {
                    row.fill([0.0; NF]);
                    if axis != 0 {
                        // a whole row of vertices lies in each holding slab: vertex `i`
                        // takes, slab by slab, its own part and then the neighbour part
                        // of record `i - 1` (the sums of the loop below, row-wise)
                        let a = if axis == 1 { j } else { k };
                        for (s, map) in &holders[a] {
                            let r = &self.reach[*s];
                            if !(r[1][0] <= j && j <= r[1][1] && r[2][0] <= k && k <= r[2][1]) {
                                continue;
                            }
                            let (i0, i1) = (r[0][0], r[0][1]);
                            let first = map.index(i0, j, k);
                            let src = &bufs[*s][first..=first + (i1 - i0)];
                            let dst = &mut row[i0..];
                            if let (Some(slot), Some(here)) = (dst.first_mut(), src.first()) {
                                for f in 0..NF {
                                    slot[f] += here[f][0];
                                }
                            }
                            for ((slot, here), before) in
                                dst.iter_mut().skip(1).zip(src.iter().skip(1)).zip(src)
                            {
                                for f in 0..NF {
                                    slot[f] += here[f][0];
                                }
                                for f in 0..NF {
                                    slot[f] += before[f][1];
                                }
                            }
                            // the neighbour part of the box's last record
                            if let (Some(slot), Some(before)) =
                                (dst.get_mut(i1 - i0 + 1), src.last())
                            {
                                for f in 0..NF {
                                    slot[f] += before[f][1];
                                }
                            }
                        }
                    } else {
                        for (i, slot) in row.iter_mut().enumerate() {
                            for (s, map) in &holders[i] {
                                if inside(*s, i, j, k) {
                                    let here = &bufs[*s][map.index(i, j, k)];
                                    for f in 0..NF {
                                        slot[f] += here[f][0];
                                    }
                                }
                                // (along a slab axis x, the record before may lie in
                                // another slab only)
                                if i > 0 && inside(*s, i - 1, j, k) {
                                    let before = &bufs[*s][map.index(i - 1, j, k)];
                                    for f in 0..NF {
                                        slot[f] += before[f][1];
                                    }
                                }
                            }
                        }
                    }
                    let row_also = &mut plane_also[j * nv[0]..(j + 1) * nv[0]];
                    for ((o, a), r) in row_out.iter_mut().zip(row_also).zip(&row) {
                        store(r, o, a);
                    }
                }
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use grid::Grid;

    #[derive(Clone, Copy, Default, Debug, PartialEq)]
    struct Count(f64);
    impl Accumulator for Count {
        fn accumulate(&mut self, o: &Self) {
            self.0 += o.0;
        }
    }

    #[test]
    fn every_vertex_weight_is_gathered_once() {
        let g = Grid::new([0.0; 3], [1.0; 3], [5, 6, 11]).unwrap();
        let lat = Lattice::new(&g);
        let mut part = SlabPartition::new(&lat);
        let xs: Vec<Vec3> = (0..500)
            .map(|p| {
                let t = p as f64 * 0.618_033_988_7;
                [t.fract(), (t * 1.7).fract(), (t * 2.3).fract()]
            })
            .collect();
        part.bin(&lat, &xs);
        let mut bufs = Vec::new();
        let mut out = vec![Count::default(); lat.num_vertices()];
        part.deposit(&mut bufs, &mut out, |p, map, buf| {
            crate::shape_functions::for_each_gimp_mapped(&lat, map, xs[p], [0.25; 3], |v, w, _| {
                buf[v].0 += w
            });
        });
        let total: f64 = out.iter().map(|c| c.0).sum();
        // every point's GIMP weights sum to one unless its support left the grid
        let inside = xs
            .iter()
            .filter(|x| crate::shape_functions::for_each_gimp(&lat, **x, [0.25; 3], |_, _, _| {}))
            .count();
        assert!((total - inside as f64).abs() < 1e-9, "{total} {inside}");
        // and equals the serial sum vertex by vertex
        let mut serial = vec![0.0; lat.num_vertices()];
        for x in &xs {
            crate::shape_functions::for_each_gimp(&lat, *x, [0.25; 3], |v, w, _| serial[v] += w);
        }
        for v in 0..serial.len() {
            assert!((serial[v] - out[v].0).abs() < 1e-12);
        }
    }

    #[test]
    fn pair_records_merge_to_the_serial_sums_on_every_slab_axis() {
        // points all over the grid, and in a part of it (slab buffers smaller than the grid)
        for (cells, spread) in [
            ([5, 6, 11], 1.0),
            ([20, 3, 2], 1.0),
            ([17, 1, 1], 1.0),
            ([9, 10, 13], 0.4),
            ([23, 7, 3], 0.3),
        ] {
            let g = Grid::new([0.0; 3], [1.0; 3], cells).unwrap();
            let lat = Lattice::new(&g);
            let xs: Vec<Vec3> = (0..700)
                .map(|p| {
                    let t = p as f64 * 0.618_033_988_7;
                    [t.fract(), (t * 1.7).fract(), (t * 2.3).fract()]
                        .map(|c| 0.35 + spread * (c - 0.35))
                })
                .collect();
            let mut part = SlabPartition::with_halo(&lat, 0);
            part.bin(&lat, &xs);
            let mut bufs = Vec::new();
            let mut out = vec![[0.0; 2]; lat.num_vertices()];
            let mut unused = vec![(); out.len()];
            part.deposit_pairs::<2, _, _, _, _>(
                &mut bufs,
                &mut out,
                &mut unused,
                |p, map, buf| {
                    let (c, t) = crate::shape_functions::linear_frame(&lat, xs[p]).unwrap();
                    let rows = crate::shape_functions::linear_rows(&lat, t);
                    let base = map.index(c[0], c[1], c[2]);
                    for r in 0..4 {
                        let rec =
                            &mut buf[base + (r & 1) * map.stride[1] + (r >> 1) * map.stride[2]];
                        for a in 0..2 {
                            rec[0][a] += rows.w[r][a];
                            rec[1][a] += p as f64 * rows.g[r][0][a];
                        }
                    }
                },
                |r, o, _| *o = *r,
            );
            let mut serial = vec![[0.0; 2]; lat.num_vertices()];
            for (p, x) in xs.iter().enumerate() {
                crate::shape_functions::for_each_linear(&lat, *x, |v, w, gr| {
                    serial[v][0] += w;
                    serial[v][1] += p as f64 * gr[0];
                });
            }
            for v in 0..serial.len() {
                assert!((serial[v][0] - out[v][0]).abs() < 1e-12, "{cells:?} {v}");
                assert!(
                    (serial[v][1] - out[v][1]).abs() < 1e-9 * 700.0,
                    "{cells:?} {v}"
                );
            }
        }
    }
}
