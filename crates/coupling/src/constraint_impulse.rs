//! The impulse the vertex constraints (symmetry planes, walls, fixed and clamped faces) give
//! a body's points in one step, a named source of the momentum ledger: the constrained
//! end-of-step vertex velocity against the unconstrained update, `m_v (u_new - u_free)`, plus
//! what they take through the PIC share `pic` of the points' update. That share interpolates
//! the end-of-step velocity, whose start-of-step part is the vertex momentum `p_v / m_v`
//! after the constraints have set it too, so they also give `pic (m_v u_v - p_v)`. The
//! points' new momentum is then exactly `P + sum_v m_v (u_free - u_v) + impulse`. Both
//! parts vanish away from the constrained vertices, so only those are visited.

use mpm::plate_body::PlateBody;
use mpm::{SolidBody, StressUpdate};

/// One vertex's part: its mass `m`, momentum `p`, start-of-step velocity `u`, constrained
/// end-of-step velocity `u_new` and unconstrained one `u_free`.
struct AtVertex {
    mass: f64,
    momentum: [f64; 3],
    start: [f64; 3],
    end: [f64; 3],
    free: [f64; 3],
}

/// Adds `m (u_new - u_free) + pic (m u - p)` over the constrained `vertices` to `out`
/// (`at` gives `None` for a vertex without mass).
fn add_over(
    out: &mut [f64; 3],
    pic: f64,
    vertices: impl Iterator<Item = usize>,
    at: impl Fn(usize) -> Option<AtVertex>,
) {
    for x in vertices.filter_map(at) {
        for a in 0..3 {
            out[a] += x.mass * (x.end[a] - x.free[a]);
            if pic != 0.0 {
                out[a] += pic * (x.mass * x.start[a] - x.momentum[a]);
            }
        }
    }
}

/// A solid in a coupled step, its unconstrained end-of-step velocity `u + dv` (`dv` per
/// vertex, the whole change the step gave it).
pub fn solid_coupled<M: StressUpdate>(body: &SolidBody<M>, dv: &[[f64; 3]], out: &mut [f64; 3]) {
    let f = &body.field;
    add_over(
        out,
        1.0 - body.settings.flip_fraction,
        body.constraints.vertices(),
        |v| {
            let (s, u) = (&f.sums[v], f.velocity[v]);
            (s.mass > 0.0).then(|| AtVertex {
                mass: s.mass,
                momentum: s.momentum,
                start: u,
                end: f.velocity_new[v],
                free: std::array::from_fn(|a| u[a] + dv[v][a]),
            })
        },
    );
}

/// A solid stepping alone ([`SolidBody::advance_vertices`]): unconstrained
/// `u + dt ((f_int + f_ext) / m + g)`.
pub fn solid_alone<M: StressUpdate>(
    body: &SolidBody<M>,
    dt: f64,
    gravity: [f64; 3],
    out: &mut [f64; 3],
) {
    let f = &body.field;
    let rule = body.settings.mass_rule;
    add_over(
        out,
        1.0 - body.settings.flip_fraction,
        body.constraints.vertices(),
        |v| {
            let (s, u, fe) = (&f.sums[v], f.velocity[v], f.external_force[v]);
            let m = s.force_mass(rule);
            (s.mass > 0.0).then(|| AtVertex {
                mass: s.mass,
                momentum: s.momentum,
                start: u,
                end: f.velocity_new[v],
                free: std::array::from_fn(|a| {
                    u[a] + dt * ((s.internal_force[a] + fe[a]) / m + gravity[a])
                }),
            })
        },
    );
}

/// A plate in a coupled step: unconstrained `u + dt f / m + dv`.
pub fn plate_coupled<M: StressUpdate>(
    body: &PlateBody<M>,
    dt: f64,
    dv: &[[f64; 3]],
    out: &mut [f64; 3],
) {
    let f = &body.field;
    add_over(
        out,
        1.0 - body.settings.flip_fraction,
        body.constraints.vertices(),
        |v| {
            let (s, u) = (&f.sums[v], f.velocity[v]);
            (s.mass > 0.0).then(|| AtVertex {
                mass: s.mass,
                momentum: s.momentum,
                start: u,
                end: f.velocity_new[v],
                free: std::array::from_fn(|a| u[a] + dt * s.force[a] / s.mass + dv[v][a]),
            })
        },
    );
}

/// A plate stepping alone ([`PlateBody::advance_vertices`]): unconstrained
/// `d (u + dt ((f + f_ext) / m + g))`, `d` its damping factor.
pub fn plate_alone<M: StressUpdate>(
    body: &PlateBody<M>,
    dt: f64,
    gravity: [f64; 3],
    out: &mut [f64; 3],
) {
    let f = &body.field;
    let damp = 1.0 / (1.0 + body.settings.damping * dt);
    add_over(
        out,
        1.0 - body.settings.flip_fraction,
        body.constraints.vertices(),
        |v| {
            let (s, u, fe) = (&f.sums[v], f.velocity[v], f.external_force[v]);
            (s.mass > 0.0).then(|| AtVertex {
                mass: s.mass,
                momentum: s.momentum,
                start: u,
                end: f.velocity_new[v],
                free: std::array::from_fn(|a| {
                    damp * (u[a] + dt * ((s.force[a] + fe[a]) / s.mass + gravity[a]))
                }),
            })
        },
    );
}
