//! Shared set-ups of the verification tests.
#![allow(dead_code, clippy::too_many_arguments)]

use constitutive::{Eos, IdealGas, SolidEos, SolidModel};
use coupling::{
    Numerics, Simulation, SimulationBuilder, SolidMaterial, SolidToCells, solid_volume_fractions,
};
use grid::{Boundaries, Grid};
use ice::{CellInit, FluidMaterial, IceConfig, IceSolver, MaterialInit};
use mpm::shape_functions::Lattice;
use mpm::{DomainFaces, SolidBody, SolidPoints, SolidSettings, VertexConstraints};

pub const P_ATM: f64 = 101325.0;

pub fn air() -> Eos {
    Eos::IdealGas(IdealGas::air_isentrope(1.2, P_ATM))
}

/// A solid box body filled with `per_cell`^3 points per cell, prestressed to `-p I`.
pub fn solid_box(
    grid: &Grid,
    lower: [f64; 3],
    upper: [f64; 3],
    rho: f64,
    model: SolidModel,
    velocity: [f64; 3],
    prestress: f64,
    faces: DomainFaces,
) -> SolidBody<SolidModel> {
    let lat = Lattice::new(grid);
    let mut pts =
        SolidPoints::fill_box(&lat, lower, upper, [2, 2, 2], rho, |_| true, |_| velocity).unwrap();
    for s in pts.stress.iter_mut() {
        *s = [-prestress, -prestress, -prestress, 0.0, 0.0, 0.0];
    }
    let settings = SolidSettings {
        sort_interval: 0,
        ..SolidSettings::default()
    };
    SolidBody::new(
        grid,
        pts,
        model,
        rho,
        settings,
        VertexConstraints::from_faces(grid, &faces),
    )
    .unwrap()
}

/// The solid's equilibration EOS: the constant bulk modulus of its elastic law, tension floor 0.
pub fn solid_eos(model: &SolidModel, rho: f64) -> SolidEos {
    model.solid_eos(rho, 0.0).unwrap()
}

/// An ICE solver with one fluid filling what the solid leaves, at pressure `p(x)`, velocity `u`.
pub fn ice_around(
    grid: &Grid,
    boundaries: Boundaries,
    fluid: Eos,
    config: IceConfig,
    solid_fraction: &[f64],
    p: impl Fn([f64; 3]) -> f64,
    u: [f64; 3],
    min_fluid_fraction: f64,
) -> IceSolver {
    let mut ice = IceSolver::new(
        grid,
        boundaries,
        vec![FluidMaterial::new("fluid", fluid)],
        config,
    )
    .unwrap();
    let mut c = 0usize;
    ice.initialize(|x| {
        // the solver visits the cells in index order
        let k = c;
        c += 1;
        CellInit {
            pressure: p(x),
            materials: vec![MaterialInit {
                volume_fraction: (1.0 - solid_fraction[k]).max(min_fluid_fraction),
                density: 0.0,
                velocity: u,
            }],
        }
    })
    .unwrap();
    ice
}

pub fn coupled(
    grid: &Grid,
    boundaries: Boundaries,
    fluid: Eos,
    config: IceConfig,
    solid: SolidMaterial,
    p: impl Fn([f64; 3]) -> f64,
    u: [f64; 3],
) -> Simulation {
    coupled_with(
        grid,
        boundaries,
        fluid,
        config,
        solid,
        p,
        u,
        SolidToCells::ShapeFunctions,
    )
}

pub fn coupled_with(
    grid: &Grid,
    boundaries: Boundaries,
    fluid: Eos,
    config: IceConfig,
    solid: SolidMaterial,
    p: impl Fn([f64; 3]) -> f64,
    u: [f64; 3],
    transfer: SolidToCells,
) -> Simulation {
    coupled_with_numerics(
        grid,
        boundaries,
        fluid,
        config,
        solid,
        p,
        u,
        Numerics {
            solid_to_cells: transfer,
            ..Numerics::default()
        },
    )
}

/// [`coupled`] with the given numerics.
pub fn coupled_with_numerics(
    grid: &Grid,
    boundaries: Boundaries,
    fluid: Eos,
    config: IceConfig,
    solid: SolidMaterial,
    p: impl Fn([f64; 3]) -> f64,
    u: [f64; 3],
    numerics: Numerics,
) -> Simulation {
    let transfer = numerics.solid_to_cells;
    let cell_p: Vec<f64> = (0..grid.num_cells())
        .map(|c| {
            let n = grid.cells();
            let (lo, h) = (grid.lower(), grid.spacing());
            let ijk = [c % n[0], (c / n[0]) % n[1], c / (n[0] * n[1])];
            p(std::array::from_fn(|a| {
                lo[a] + (ijk[a] as f64 + 0.5) * h[a]
            }))
        })
        .collect();
    let frac = solid_volume_fractions(grid, &solid, transfer, Some(&cell_p)).unwrap();
    let ice = ice_around(grid, boundaries, fluid, config, &frac, p, u, 0.0);
    SimulationBuilder::new(*grid, boundaries)
        .ice(ice)
        .solid(solid.name.clone(), solid.body, solid.equilibration.eos)
        .numerics(numerics)
        .build()
        .unwrap()
}

pub fn solid_material(name: &str, body: SolidBody<SolidModel>, eos: SolidEos) -> SolidMaterial {
    SolidMaterial {
        name: name.into(),
        body,
        equilibration: coupling::SolidInEquilibration::new(eos),
    }
}

/// One cell's start for [`two_fluids`]: pressure, whether the first fluid (else the second)
/// fills it, the fraction it fills (what the Lagrangian materials leave), its velocity.
pub struct TwoFluidCell {
    pub pressure: f64,
    pub first: bool,
    pub free: f64,
    pub velocity: [f64; 3],
}

/// Two barotropic fluids with infinite exchange (and a cavitation cut-off when given): every
/// cell holds one of them, filling `free` of it, and a 1e-9 trace of the other, both at the
/// cell's velocity. `cell(x, c)` gives each cell's start (c the cell index, in order).
pub fn two_fluids(
    grid: &Grid,
    boundaries: Boundaries,
    first: (&str, Eos),
    second: (&str, Eos),
    cavitation: Option<f64>,
    cell: impl FnMut([f64; 3], usize) -> TwoFluidCell,
) -> IceSolver {
    let config = IceConfig {
        thermal: false,
        exchange: ice::MomentumExchange::Infinite,
        cavitation: cavitation.map(|pressure| ice::Cavitation { pressure }),
        ..IceConfig::default()
    };
    two_fluids_with(grid, boundaries, first, second, config, cell)
}

/// [`two_fluids`] with the given solver configuration.
pub fn two_fluids_with(
    grid: &Grid,
    boundaries: Boundaries,
    first: (&str, Eos),
    second: (&str, Eos),
    config: IceConfig,
    mut cell: impl FnMut([f64; 3], usize) -> TwoFluidCell,
) -> IceSolver {
    let mut ice = IceSolver::new(
        grid,
        boundaries,
        vec![
            FluidMaterial::new(first.0, first.1),
            FluidMaterial::new(second.0, second.1),
        ],
        config,
    )
    .unwrap();
    let mut c = 0usize;
    ice.initialize(|x| {
        let s = cell(x, c);
        c += 1;
        let f = |on: bool| if on { s.free } else { 1e-9 };
        let material = |on: bool| MaterialInit {
            volume_fraction: f(on),
            density: 0.0,
            velocity: s.velocity,
        };
        CellInit {
            pressure: s.pressure,
            materials: vec![material(s.first), material(!s.first)],
        }
    })
    .unwrap();
    ice
}
