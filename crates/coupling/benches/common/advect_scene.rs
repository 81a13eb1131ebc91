//! The `advect` scene (Uintah MPMICE's `advect`: an elastic-plastic copper block and the air
//! around it moving at 10 m/s) for the coupled-step benchmark and the `coupled_rate` example.
use constitutive::{Eos, IdealGas, SolidModel};
use coupling::{
    Numerics, Simulation, SimulationBuilder, SolidInEquilibration, SolidMaterial, SolidToCells,
    TimeStepControl, solid_volume_fractions,
};
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{CellInit, FluidMaterial, IceConfig, IceSolver, MaterialInit, MomentumExchange};
use mpm::shape_functions::Lattice;
use mpm::{DomainFaces, SolidBody, SolidPoints, SolidSettings, VertexConstraints};

pub const P: f64 = 101325.0;

pub fn ice(grid: &Grid, frac: &[f64], u: [f64; 3]) -> IceSolver {
    let config = IceConfig {
        thermal: false,
        exchange: MomentumExchange::Infinite,
        ..IceConfig::default()
    };
    let air = Eos::IdealGas(IdealGas::air_isentrope(1.2, P));
    let mut s = IceSolver::new(
        grid,
        Boundaries::uniform(BoundaryKind::Outflow),
        vec![FluidMaterial::new("air", air)],
        config,
    )
    .unwrap();
    let mut c = 0;
    s.initialize(|_| {
        let f = (1.0 - frac[c]).max(1e-8);
        c += 1;
        CellInit {
            pressure: P,
            materials: vec![MaterialInit {
                volume_fraction: f,
                density: 1.2,
                velocity: u,
            }],
        }
    })
    .unwrap();
    s
}

/// `n^3` cells of 1 cm, a centred `block^3`-cell copper block with 2^3 points per cell.
pub fn advect_scene(n: usize, block: usize, max_retries: usize) -> Simulation {
    let h = 0.01;
    let grid = Grid::from_spacing([0.0; 3], [h; 3], [n, n, n]).unwrap();
    let u = [10.0, 0.0, 0.0];
    let copper = SolidModel::j2(117e9, 0.35, 70e6, 100e6).unwrap();
    let lo = ((n - block) / 2) as f64 * h;
    let hi = lo + block as f64 * h;
    let mut pts = SolidPoints::fill_box(
        &Lattice::new(&grid),
        [lo; 3],
        [hi; 3],
        [2, 2, 2],
        8930.0,
        |_| true,
        |_| u,
    )
    .unwrap();
    for s in pts.stress.iter_mut() {
        *s = [-P, -P, -P, 0.0, 0.0, 0.0];
    }
    let body = SolidBody::new(
        &grid,
        pts,
        copper,
        8930.0,
        SolidSettings::default(),
        VertexConstraints::from_faces(&grid, &DomainFaces::free()),
    )
    .unwrap();
    let eos = copper.solid_eos(8930.0, 0.0).unwrap();
    let solid = SolidMaterial {
        name: "copper".into(),
        body,
        equilibration: SolidInEquilibration::new(eos),
    };
    let frac = solid_volume_fractions(&grid, &solid, SolidToCells::ShapeFunctions, None).unwrap();
    let numerics = Numerics {
        time_step: TimeStepControl {
            max_retries,
            ..TimeStepControl::default()
        },
        ..Numerics::default()
    };
    SimulationBuilder::new(grid, Boundaries::uniform(BoundaryKind::Outflow))
        .ice(ice(&grid, &frac, u))
        .solid("copper", solid.body, eos)
        .numerics(numerics)
        .build()
        .unwrap()
}
