//! Verification 6: a steel cylinder at 600 m/s enters water through a thin aluminium plate.
//!
//! It must perforate the plate and penetrate (not bounce off, the known failure of a naive
//! single-velocity-field MPM), decelerate by the drag of its flat nose,
//! `m dv/dt = -rho C_d A v^2 / 2`, i.e. `v(x) = v0 exp(-rho C_d A x / (2 m))` along its
//! path `x`, and open a cavity behind it. The drag coefficient of a flat disc cavitator at
//! zero cavitation number is `C_d = 0.82` (May, "Water entry and the cavity-running
//! behavior of missiles", NAVSEA Hydroballistics Advisory Committee, 1975; Logvinovich's
//! `C_d = 0.82 (1 + sigma)` at sigma ~ 0 here, since `sigma = 2 (p - p_c) / (rho v^2)` is
//! 6e-4 at 600 m/s). The C_d fitted to the simulated `ln v(x)` over the water path (from
//! 4 cm, after the entry's transient, to 12 cm, in a tank 18 cm wide so that the walls do
//! not confine the cavity) is compared with 0.82; the cylinder is resolved by two to four
//! cells in radius. The water slips freely along the cylinder ([`coupling::solid_slip`]);
//! with the seed's locked exchange it is plowed along instead.
//!
//! Quarter symmetry (planes x = 0, y = 0), walls elsewhere. The plate spans the water
//! surface z = 0 with clamped outer edges and softening failure; air above, Tait water
//! (cavitation cut-off 0 Pa) below.
mod common;
use common::*;
use constitutive::{Eos, Softening, SolidModel, Tait};
use coupling::{
    Numerics, PlateMaterial, SimulationBuilder, SolidInEquilibration, SolidMaterial, SolidToCells,
    plate_volume_fractions, solid_volume_fractions,
};
use grid::{Boundaries, BoundaryKind, Grid};
use mpm::shape_functions::Lattice;
use mpm::{
    DomainFaces, FaceCondition, LayerPlacement, Layers, PlateBody, PlatePoints, PlateSettings,
    SolidBody, SolidPoints, SolidSettings, VertexConstraints,
};

const CD_DISC: f64 = 0.82;

/// Eulerian state, projectile positions, plate positions and failure flags.
type FinalState = (ice::IceState, Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<bool>);

struct Measured {
    /// Fitted drag coefficient over the water path.
    cd: f64,
    /// Nose depth below the surface at the end (m), velocity at the end over v0.
    depth: f64,
    v_end: f64,
    /// Failed plate points within two radii of the axis, and beyond four, over the points
    /// there.
    failed: f64,
    failed_far: f64,
    /// Cavity (air and void below the surface) over the volume the cylinder's nose swept
    /// below the surface.
    cavity: f64,
    mass_drift: f64,
    steps: usize,
    /// The largest energy imbalance of the ledger over the run (> 0: energy created) and
    /// the initial energy (J).
    max_energy_imbalance: f64,
    initial_energy: f64,
    /// The final state: Eulerian, projectile points, plate points.
    state: FinalState,
}

/// What the exploration varies.
#[derive(Clone, Copy)]
struct Options {
    plate: bool,
    transfer: SolidToCells,
    /// Free slip of the water along the cylinder ([`coupling::solid_slip`]).
    slip: bool,
    /// Half width of the (quarter-symmetric) tank and its depth below the surface (m).
    half: f64,
    bottom: f64,
    /// The drag fit starts at this nose depth (m).
    fit_from: f64,
    /// The tank's bottom is a wall for the cylinder too (a symmetry plane of its points),
    /// so that it can come to rest on it.
    wall_below: bool,
    /// [`Numerics::solid_force_at_vertices`].
    force_at_vertices: bool,
}

const THROUGH_PLATE: Options = Options {
    plate: true,
    transfer: SolidToCells::ShapeFunctions,
    slip: true,
    half: 0.06,
    bottom: 0.3,
    fit_from: 0.023,
    wall_below: false,
    force_at_vertices: true,
};

const NO_PLATE: Options = Options {
    plate: false,
    ..THROUGH_PLATE
};

fn projectile_into_water(dx: f64, depth_end: f64) -> Measured {
    projectile_with(dx, depth_end, THROUGH_PLATE)
}

fn projectile_with(dx: f64, depth_end: f64, opt: Options) -> Measured {
    let (a, len, rho_s, v0) = (0.0115, 0.058, 7833.0, 600.0);
    let half = opt.half;
    let (z_lo, z_hi) = (-(opt.bottom / dx).round() * dx, (0.1 / dx).round() * dx);
    let n = [
        (half / dx).round() as usize,
        (half / dx).round() as usize,
        ((z_hi - z_lo) / dx).round() as usize,
    ];
    let grid = Grid::from_spacing([0.0, 0.0, z_lo], [dx; 3], n).unwrap();
    let lat = Lattice::new(&grid);
    let mut sym = DomainFaces::free();
    sym.lower[0] = FaceCondition::Symmetry;
    sym.lower[1] = FaceCondition::Symmetry;
    if opt.wall_below {
        sym.lower[2] = FaceCondition::Symmetry;
    }
    // the projectile: a flat-nosed cylinder, nose 2 cells above the plate
    let z_nose = 2.0 * dx;
    let steel = SolidModel::j2(200e9, 0.29, 248e6, 202e6).unwrap();
    let pts = SolidPoints::fill_box(
        &lat,
        [0.0, 0.0, z_nose],
        [a + dx, a + dx, z_nose + len],
        [2, 2, 2],
        rho_s,
        |x| x[0] * x[0] + x[1] * x[1] < a * a,
        |_| [0.0, 0.0, -v0],
    )
    .unwrap();
    let mass = 4.0 * pts.total_mass();
    let body = SolidBody::new(
        &grid,
        pts,
        steel,
        rho_s,
        SolidSettings {
            sort_interval: 0,
            ..SolidSettings::default()
        },
        VertexConstraints::from_faces(&grid, &sym),
    )
    .unwrap();
    let solid = SolidMaterial {
        name: "projectile".into(),
        body,
        equilibration: SolidInEquilibration::new(steel.solid_eos(rho_s, 0.0).unwrap()),
    };
    // the plate: 1 mm aluminium on the surface, clamped at the outer walls
    let (rho_p, h) = (2700.0, 0.001);
    let alu = SolidModel::j2(70e9, 0.33, 100e6, 500e6)
        .unwrap()
        .with_failure(Softening::new(0.1, 0.05).unwrap())
        .unwrap();
    let mut pp = PlatePoints::new(Layers::new(LayerPlacement::Gauss, 3).unwrap());
    for j in 0..2 * n[1] {
        for i in 0..2 * n[0] {
            let x = [
                (i as f64 + 0.5) * dx / 2.0,
                (j as f64 + 0.5) * dx / 2.0,
                0.0,
            ];
            pp.push(rho_p, dx * dx / 4.0, h, x, [0.0; 3], [0.0, 0.0, 1.0])
                .unwrap();
        }
    }
    let mut clamp = sym;
    clamp.upper[0] = FaceCondition::Fixed;
    clamp.upper[1] = FaceCondition::Fixed;
    let mut plate_body = PlateBody::new(
        &grid,
        pp,
        alu,
        rho_p,
        PlateSettings::default(),
        VertexConstraints::from_faces(&grid, &clamp),
    )
    .unwrap();
    // the flat plate's rotation would limit the step to 5e-8 s: its rotary inertia is
    // scaled to the membrane limit (bending hardly matters for a perforated 1 mm sheet)
    plate_body.settings.rotary_inertia_scale = plate_body.time_steps().scale_to_membrane(1.0);
    let plate = PlateMaterial {
        name: "plate".into(),
        body: plate_body,
        equilibration: SolidInEquilibration::new(alu.solid_eos(rho_p, 0.0).unwrap()),
    };
    let p_cells = vec![P_ATM; grid.num_cells()];
    let f_solid = solid_volume_fractions(&grid, &solid, opt.transfer, Some(&p_cells)).unwrap();
    let f_plate = if opt.plate {
        plate_volume_fractions(&grid, &plate, Some(&p_cells)).unwrap()
    } else {
        vec![0.0; grid.num_cells()]
    };
    let water = Eos::Tait(Tait::new(1000.0, 3.31e8, 7.15, P_ATM).unwrap());
    let mut b = Boundaries::uniform(BoundaryKind::Wall);
    b.lower[0] = BoundaryKind::Symmetry;
    b.lower[1] = BoundaryKind::Symmetry;
    let water = ("water", water);
    let ice = if std::env::var("PROJECTILE_THERMAL_MIX").is_ok() {
        // exploration: thermal air (energy equation on), the water holding 1% air (the
        // wing tank's fill)
        let gas = constitutive::IdealGas::air();
        let rho_air = P_ATM / (gas.gas_constant() * 293.15);
        let mut ice = ice::IceSolver::new(
            &grid,
            b,
            vec![
                ice::FluidMaterial::new(water.0, water.1),
                ice::FluidMaterial::new("air", Eos::IdealGas(gas)),
            ],
            ice::IceConfig {
                thermal: true,
                exchange: ice::MomentumExchange::Infinite,
                cavitation: Some(ice::Cavitation { pressure: 0.0 }),
                ..ice::IceConfig::default()
            },
        )
        .unwrap();
        let mut c = 0usize;
        ice.initialize(|x| {
            let free = (1.0 - f_solid[c] - f_plate[c]).max(0.0);
            c += 1;
            let (fw, fa) = if x[2] < 0.0 {
                (0.99 * free, 0.01 * free)
            } else {
                (1e-9 * free, free)
            };
            ice::CellInit {
                pressure: P_ATM,
                materials: vec![
                    ice::MaterialInit {
                        volume_fraction: fw,
                        density: 0.0,
                        velocity: [0.0; 3],
                    },
                    ice::MaterialInit {
                        volume_fraction: fa,
                        density: rho_air,
                        velocity: [0.0; 3],
                    },
                ],
            }
        })
        .unwrap();
        ice
    } else {
        two_fluids(&grid, b, water, ("air", air()), Some(0.0), |x, k| {
            TwoFluidCell {
                pressure: P_ATM,
                first: x[2] < 0.0,
                free: (1.0 - f_solid[k] - f_plate[k]).max(1e-6),
                velocity: [0.0; 3],
            }
        })
    };
    let mut builder = SimulationBuilder::new(grid, b).ice(ice).solid(
        solid.name,
        solid.body,
        solid.equilibration.eos,
    );
    if opt.plate {
        builder = builder.plate(plate.name, plate.body, plate.equilibration.eos);
    }
    let mut sim = builder
        .numerics(Numerics {
            solid_to_cells: opt.transfer,
            solid_slip: opt.slip,
            solid_force_at_vertices: opt.force_at_vertices,
            ..Numerics::default()
        })
        .build()
        .unwrap();
    let mass0 = sim.totals().mass;
    let initial_energy = sim.totals().energy();
    let mut max_energy_imbalance = 0.0f64;
    let mut path = Vec::new();
    let mut steps = 0;
    let t_max = 2.0 * (z_nose + depth_end) / v0;
    loop {
        let pts = &sim.solids[0].body.points;
        let nose = pts
            .position
            .iter()
            .map(|x| x[2])
            .fold(f64::INFINITY, f64::min);
        let v = -pts.momentum()[2] / pts.total_mass();
        path.push((-nose, v));
        if -nose >= depth_end || sim.time() >= t_max || v <= 0.0 {
            break;
        }
        let summary = sim.step_towards(t_max).unwrap().clone();
        max_energy_imbalance = max_energy_imbalance.max(sim.ledger().energy_imbalance());
        if std::env::var("PROJECTILE_TRACE").is_ok() && steps % 20 == 0 {
            let ice = sim.ice.as_ref().unwrap();
            let l = ice.layout();
            for k in 0..2 {
                let mut best = (0.0f64, 0usize, 0.0f64);
                for c in 0..l.num_cells() {
                    let i = c * 2 + k;
                    let m = ice.state.mass[i];
                    let th = ice.volume_fraction(k, c);
                    if m > 0.0 && th > 1e-3 {
                        let u = (0..3)
                            .map(|d| (ice.state.momentum[3 * i + d] / m).powi(2))
                            .sum::<f64>()
                            .sqrt();
                        if u > best.0 {
                            best = (u, c, th);
                        }
                    }
                }
                println!(
                    "  material {k}: max speed {:.3e} in cell {:?} (theta {:.2e}, p {:.3e})",
                    best.0,
                    l.coords(best.1),
                    best.2,
                    ice.state.pressure[best.1]
                );
            }
            println!(
                "step {steps} t {:.3e} dt {:.3e} by {} nose {:.4} v {:.1}",
                sim.time(),
                summary.dt,
                summary.limited_by,
                -nose,
                v
            );
            let parts: Vec<String> = sim
                .totals_by_component()
                .iter()
                .map(|(c, t)| format!("{c} {:.4e} + {:.4e}", t.kinetic_energy, t.internal_energy))
                .collect();
            println!(
                "  energy: {}; imbalance {:.4e}",
                parts.join(", "),
                sim.ledger().energy_imbalance()
            );
        }
        steps += 1;
    }
    let (depth, v_end) = *path.last().unwrap();
    // least squares of ln v against the nose depth from `fit_from` (two radii) on
    if std::env::var("PROJECTILE_TRACE").is_ok() {
        // the local C_d over each centimetre of the path
        let mut from = 0;
        for (i, p) in path.iter().enumerate() {
            if p.0 - path[from].0 >= 0.01 || i + 1 == path.len() {
                let q = path[from];
                let cd_local = -(p.1 / q.1).ln() / (p.0 - q.0) * 2.0 * mass
                    / (1000.0 * std::f64::consts::PI * a * a);
                println!(
                    "  depth {:.3}..{:.3} m: v {:.1} m/s, local C_d {cd_local:.3}",
                    q.0, p.0, p.1
                );
                from = i;
            }
        }
    }
    let fit: Vec<(f64, f64)> = path
        .iter()
        .filter(|p| p.0 >= opt.fit_from)
        .map(|p| (p.0, p.1.ln()))
        .collect();
    let nf = fit.len() as f64;
    let (sx, sy) = fit.iter().fold((0.0, 0.0), |s, p| (s.0 + p.0, s.1 + p.1));
    let (mx, my) = (sx / nf, sy / nf);
    let (sxy, sxx) = fit.iter().fold((0.0, 0.0), |s, p| {
        (s.0 + (p.0 - mx) * (p.1 - my), s.1 + (p.0 - mx) * (p.0 - mx))
    });
    let slope = sxy / sxx;
    let area = std::f64::consts::PI * a * a;
    let cd = -slope * 2.0 * mass / (1000.0 * area);
    // failed plate points within two radii of the axis (the hole) and beyond four
    let no_plate = PlatePoints::new(Layers::new(LayerPlacement::Gauss, 3).unwrap());
    let pp = sim.plates.first().map_or(&no_plate, |p| &p.body.points);
    let share = |sel: &dyn Fn(f64) -> bool| {
        let (mut n, mut f) = (0.0, 0.0);
        for (x, failed) in pp.position.iter().zip(&pp.failed) {
            if sel(x[0].hypot(x[1])) {
                n += 1.0;
                if *failed {
                    f += 1.0;
                }
            }
        }
        f / n
    };
    let failed = share(&|r| r < 2.0 * a);
    let failed_far = share(&|r| r > 4.0 * a);
    let ice = sim.ice.as_ref().unwrap();
    let l = ice.layout();
    let v_cell = grid.cell_volume();
    // the cavity: air and void below the surface
    let mut cavity = 0.0;
    for cc in 0..l.num_cells() {
        let k = cc / (n[0] * n[1]);
        let z = z_lo + (k as f64 + 0.5) * dx;
        if z < 0.0 {
            cavity += 4.0 * v_cell * (ice.volume_fraction(1, cc) + ice.state.void_fraction[cc]);
        }
    }
    let swept = area * depth;
    let state = (
        ice.state.clone(),
        sim.solids[0].body.points.position.clone(),
        pp.position.clone(),
        pp.failed.clone(),
    );
    Measured {
        cd,
        depth,
        v_end: v_end / v0,
        failed,
        failed_far,
        cavity: cavity / swept,
        mass_drift: (sim.totals().mass - mass0).abs() / mass0,
        steps,
        max_energy_imbalance,
        initial_energy,
        state,
    }
}

fn report(dx: f64, m: &Measured) {
    println!(
        "verify: coupling projectile into water dx = {:.1} mm (radius/dx {:.1}): nose at depth \
         {:.3} m, v/v0 {:.3}, fitted C_d {:.3} against the disc's {CD_DISC} ({:+.0}%), plate \
         points failed {:.0}% within two radii, {:.0}% beyond four, cavity {:.2} of the swept volume, {} steps, mass drift {:.1e}",
        dx * 1e3,
        0.0115 / dx,
        m.depth,
        m.v_end,
        m.cd,
        100.0 * (m.cd / CD_DISC - 1.0),
        100.0 * m.failed,
        100.0 * m.failed_far,
        m.cavity,
        m.steps,
        m.mass_drift
    );
}

/// Through the plate, at dx = 6 mm (radius/dx 1.9), to 6 cm: the cylinder perforates the
/// plate (the points around the axis fail) and penetrates without bouncing, a cavity opens
/// (air and void below the surface exceed the volume the nose swept), mass exact. The drag
/// is reported: the failed plate points ahead of the nose add to it (fitted C_d 3.4-3.5
/// here, against 1.5 without the plate).
#[test]
fn a_projectile_perforates_the_plate_and_penetrates_the_water() {
    let dx = 0.006;
    let m = projectile_into_water(dx, 0.06);
    report(dx, &m);
    assert!(m.depth >= 0.06, "depth {}", m.depth);
    assert!(m.v_end > 0.5, "v/v0 {}", m.v_end);
    assert!(m.failed > 0.5, "failed {}", m.failed);
    assert!(m.cavity > 1.0, "cavity {}", m.cavity);
    assert!(m.mass_drift < 1e-12);
}

/// Straight into the water (no plate), dx = 6 mm, to 6 cm in the 12 cm tank: with the
/// seed's locked exchange the cylinder plows the water of its whole S1 footprint along
/// (fitted C_d 6.0, 7.3 times the disc's 0.82); with free slip the water flows past it.
/// Asserted: locked above 4 x 0.82, slip within a factor 2 of 0.82 (the measurement of the
/// drag itself is `projectile_drag_is_the_disc_cavitators`).
#[test]
fn free_slip_lets_the_water_past_the_projectile() {
    let dx = 0.006;
    let slip = projectile_with(dx, 0.06, NO_PLATE);
    report(dx, &slip);
    let locked = projectile_with(
        dx,
        0.06,
        Options {
            slip: false,
            ..NO_PLATE
        },
    );
    report(dx, &locked);
    assert!(locked.cd > 4.0 * CD_DISC, "locked C_d {}", locked.cd);
    assert!(
        slip.cd < 2.0 * CD_DISC && slip.cd > 0.5 * CD_DISC,
        "slip C_d {}",
        slip.cd
    );
    assert!(slip.mass_drift < 1e-12 && locked.mass_drift < 1e-12);
}

/// Solid, plate (with wall faces and failure) and two fluids: 1 and 2 threads give the same
/// state bit for bit.
#[test]
fn projectile_entry_is_identical_with_one_and_two_threads() {
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let run = || projectile_into_water(0.006, 0.01).state;
    let a = pool(1).install(run);
    let b = pool(2).install(run);
    assert!(a.0 == b.0, "Eulerian states differ");
    assert!(a.1 == b.1, "projectile points differ");
    assert!(a.2 == b.2 && a.3 == b.3, "plate points differ");
}

/// The drag measurement: no plate, an 18 cm wide tank (the cavity stays clear of the
/// walls: a 12 cm tank gives 1.9 over 5-20 cm), the fit over 4 to 12 cm of path (after
/// the entry's transient).
const DRAG: Options = Options {
    half: 0.09,
    fit_from: 0.04,
    ..NO_PLATE
};

/// Straight into the water at dx = 6 mm (radius/dx 1.9), to 12 cm: the fitted C_d is the
/// disc cavitator's 0.82 within 10% (measured 0.795).
#[test]
fn projectile_drag_is_the_disc_cavitators() {
    let dx = 0.006;
    let m = projectile_with(dx, 0.12, DRAG);
    report(dx, &m);
    assert!((m.cd / CD_DISC - 1.0).abs() < 0.1, "C_d {}", m.cd);
    assert!(m.cavity > 1.0, "cavity {}", m.cavity);
    assert!(m.mass_drift < 1e-12);
}

/// A steel cylinder at 600 m/s driven through 7.8 cm of water, locked to it (the seed's
/// exchange, which drags the most), onto the tank's bottom, where it comes to rest: its
/// kinetic energy goes into the water and into its own plastic work. With the body's
/// internal force on its own vertices ([`Numerics::solid_force_at_vertices`], the default)
/// the ledger's energy imbalance (what the named sources do not explain) never rises above
/// its start (0) and ends near -3.3e3 J (dissipated) of 9.4e3 J: asserted below 1e-3 of the
/// initial energy. With the seed's transfer (the force through the cells) the body stores
/// more than the kinetic energy it loses and the imbalance rises to +8.1e3 J: reported, not
/// asserted (the seed's way, kept as an option).
#[test]
fn projectile_stopped_by_the_tank_bottom_creates_no_energy_with_the_force_at_vertices() {
    let dx = 0.006;
    for force_at_vertices in [true, false] {
        let m = projectile_with(
            dx,
            0.2,
            Options {
                slip: false,
                half: 0.09,
                bottom: 0.08,
                wall_below: true,
                force_at_vertices,
                ..NO_PLATE
            },
        );
        let how = if force_at_vertices {
            "force at vertices"
        } else {
            "force through the cells"
        };
        println!(
            "verify: coupling projectile stopped by the tank bottom dx = {:.1} mm, locked, {how}: nose at {:.4} m, v/v0 {:.3}, largest energy imbalance {:.3e} J of {:.4e} J, {} steps, mass drift {:.1e}",
            dx * 1e3,
            m.depth,
            m.v_end,
            m.max_energy_imbalance,
            m.initial_energy,
            m.steps,
            m.mass_drift
        );
        assert!(m.mass_drift < 1e-12);
        if force_at_vertices {
            assert!(m.v_end < 0.05, "v/v0 {}", m.v_end);
            assert!(
                m.max_energy_imbalance < 1e-3 * m.initial_energy,
                "energy created: {} J of {} J",
                m.max_energy_imbalance,
                m.initial_energy
            );
        }
    }
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_projectile_into_water() {
    // Through the plate at dx = 4 mm (radius/dx 2.9) to 12 cm in the 18 cm tank: the plate's
    // failed points, pushed ahead of the nose and locked to the water, add to the disc's
    // drag. Asserted: below 1.5 x 0.82. Measured 1.081 over 4-12 cm (1.057 at dx = 6 mm).
    // (While cells a body filled to 9/10 were kept locked to the fluids, it was 1.42, and
    // 1.29 at dx = 6 mm.)
    let dx = 0.004;
    let m = projectile_with(
        dx,
        0.12,
        Options {
            half: 0.09,
            fit_from: 0.04,
            ..THROUGH_PLATE
        },
    );
    report(dx, &m);
    assert!(m.depth >= 0.12, "depth {}", m.depth);
    assert!(m.v_end > 0.3, "v/v0 {}", m.v_end);
    assert!(m.failed > 0.5, "failed {}", m.failed);
    assert!(m.cavity > 1.0, "cavity {}", m.cavity);
    assert!(m.cd < 1.5 * CD_DISC, "C_d {}", m.cd);
    assert!(m.mass_drift < 1e-12);
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_projectile_drag_converges() {
    // No plate, free slip, the 18 cm tank, to 12 cm at radius/dx 1.9, 2.9 and 3.8.
    // Measured: C_d 0.795, 0.781 and 0.779; mass drift 2.9e-13, 2.2e-13 and 2.4e-12.
    // Asserted: within 10% of the disc's 0.82 at every resolution, the two finer within 5%
    // of each other. (With the seed's transfer of the cylinder's internal force, through the
    // cells, the fit was 0.806, 0.808 and 1.103: at radius/dx 3.8 the local C_d rose from
    // 0.72-0.85 to 1.47 after 7.4 cm of path.)
    let mut cds = Vec::new();
    for dx in [0.006, 0.004, 0.003] {
        let m = projectile_with(dx, 0.12, DRAG);
        report(dx, &m);
        assert!((m.cd / CD_DISC - 1.0).abs() < 0.1, "dx {dx}: C_d {}", m.cd);
        assert!(m.mass_drift < 1e-11, "dx {dx}: mass drift {}", m.mass_drift);
        cds.push(m.cd);
    }
    assert!((cds[2] / cds[1] - 1.0).abs() < 0.05, "C_d {cds:?}");
}

/// Exploration: `PROJECTILE_DX` (m), `PROJECTILE_DEPTH` (m), `PROJECTILE_PLATE` (0/1),
/// `PROJECTILE_TRANSFER` (`shape`/`domains`), `PROJECTILE_SLIP` (0/1), `PROJECTILE_HALF`
/// and `PROJECTILE_BOTTOM` (the tank's half width and depth, m), `PROJECTILE_FIT_FROM` (the
/// depth the drag fit starts at, m), `PROJECTILE_WALL` (0/1: the bottom a wall for the
/// cylinder too); `PROJECTILE_TRACE` prints the step, its limit and the
/// fastest cell of each fluid every 20 steps, and the local C_d per centimetre of path.
#[test]
#[ignore = "exploration, driven by environment variables"]
fn explore_projectile_into_water() {
    let var = |k: &str, d: &str| std::env::var(k).unwrap_or_else(|_| d.to_string());
    let dx: f64 = var("PROJECTILE_DX", "0.006").parse().unwrap();
    let depth: f64 = var("PROJECTILE_DEPTH", "0.06").parse().unwrap();
    let opt = Options {
        plate: var("PROJECTILE_PLATE", "1") == "1",
        transfer: if var("PROJECTILE_TRANSFER", "shape") == "domains" {
            SolidToCells::PointDomains
        } else {
            SolidToCells::ShapeFunctions
        },
        slip: var("PROJECTILE_SLIP", "1") == "1",
        half: var("PROJECTILE_HALF", "0.06").parse().unwrap(),
        bottom: var("PROJECTILE_BOTTOM", "0.3").parse().unwrap(),
        fit_from: var("PROJECTILE_FIT_FROM", "0.023").parse().unwrap(),
        wall_below: var("PROJECTILE_WALL", "0") == "1",
        force_at_vertices: var("PROJECTILE_FORCE_AT_VERTICES", "1") == "1",
    };
    let m = projectile_with(dx, depth, opt);
    report(dx, &m);
}
