//! Semantic validation of a deserialized scene, in the file's own units, with every problem
//! located through the [`SourceSpans`] of its text. Also records which defaults were taken.

use crate::body::{Body, Nose, PlateSurface, SolidShape};
use crate::diagnostic::{Diagnostic, Severity};
use crate::domain::{Boundaries, Face, Vec3};
use crate::effect::{Effect, Exchange};
use crate::field_path::FieldPath;
use crate::material::{Eos, FailureModel, LayerPlacement, Material, MaterialClass, Response};
use crate::probe::Probe;
use crate::region::{Fill, RegionShape};
use crate::run_control::Interval;
use crate::scene::Scene;
use crate::source_spans::SourceSpans;
use std::fmt::Display;
use std::path::Path;

/// Most through-thickness layers a plate may have.
pub const MAX_LAYERS: usize = 16;
/// Most points per cell and axis.
pub const MAX_POINTS_PER_CELL: usize = 8;
/// Most cells a grid may have (2^31).
pub const MAX_CELLS: usize = 1 << 31;
/// Tolerance on the sum of volume fractions.
pub const FRACTION_SUM_TOLERANCE: f64 = 1e-9;

/// A default that a scene did not override.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DefaultUsed {
    /// Field path, e.g. `numerics.pressure`.
    pub path: String,
    /// The value taken, as it would be written (in the file's units).
    pub value: String,
}

/// What a referenced mesh file is used for, so an inspector knows what to require of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshUse {
    /// The shape of an initial region: a closed surface bounding a volume.
    Region,
    /// A solid body to fill with points: a closed surface bounding a volume.
    Solid,
    /// A plate body's mid-surface: any surface mesh.
    Plate,
}

impl MeshUse {
    /// Whether the mesh must be a closed surface.
    pub fn needs_closed_surface(self) -> bool {
        !matches!(self, MeshUse::Plate)
    }
}

impl std::fmt::Display for MeshUse {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            MeshUse::Region => "region",
            MeshUse::Solid => "solid-body",
            MeshUse::Plate => "plate",
        })
    }
}

/// Reads the mesh files a scene references while it is validated, so that a broken mesh is
/// reported at the scene entry that names it. The scene crate reads no mesh format itself; the
/// app supplies an inspector backed by its mesh readers.
pub trait MeshInspector {
    /// Reads `file` (already resolved against the scene's directory) for `usage`, with mesh
    /// coordinates in units of `metres_per_unit`; the error says what is wrong, with the
    /// mesh's own file and line where it has them.
    fn inspect(&self, file: &Path, usage: MeshUse, metres_per_unit: f64) -> Result<(), String>;
}

/// `a/b/../c` -> `a/c` without touching the file system, so messages name meshes plainly.
fn lexically_normal(p: &Path) -> std::path::PathBuf {
    use std::path::Component;
    let mut out = std::path::PathBuf::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir
                if matches!(out.components().next_back(), Some(Component::Normal(_))) =>
            {
                out.pop();
            }
            other => out.push(other.as_os_str()),
        }
    }
    if out.as_os_str().is_empty() {
        out.push(".");
    }
    out
}

pub(crate) struct Validator<'a> {
    spans: &'a SourceSpans,
    file: &'a str,
    base_dir: &'a Path,
    meshes: Option<&'a dyn MeshInspector>,
    metres_per_unit: f64,
    pub(crate) diagnostics: Vec<(usize, Diagnostic)>,
    pub(crate) defaults: Vec<DefaultUsed>,
}

fn root() -> FieldPath {
    FieldPath::root()
}

fn fmt_vec(v: Vec3) -> String {
    format!("({}, {}, {})", v[0], v[1], v[2])
}

fn norm(v: Vec3) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn quoted_list<'s>(names: impl Iterator<Item = &'s str>) -> String {
    let v: Vec<String> = names.map(|n| format!("{n:?}")).collect();
    if v.is_empty() {
        "(none)".to_string()
    } else {
        v.join(", ")
    }
}

impl<'a> Validator<'a> {
    pub(crate) fn new(spans: &'a SourceSpans, file: &'a str, base_dir: &'a Path) -> Self {
        Self {
            spans,
            file,
            base_dir,
            meshes: None,
            metres_per_unit: 1.0,
            diagnostics: Vec::new(),
            defaults: Vec::new(),
        }
    }

    /// Lets `inspector` read every mesh file the scene references (see [`MeshInspector`]).
    pub(crate) fn with_mesh_inspector(mut self, inspector: Option<&'a dyn MeshInspector>) -> Self {
        self.meshes = inspector;
        self
    }

    /// Byte offset of a path, or of its nearest written ancestor.
    fn offset(&self, path: &FieldPath) -> usize {
        let mut p = path.clone();
        loop {
            if let Some(s) = self.spans.find(&p) {
                return s.start;
            }
            if p.is_root() {
                return 0;
            }
            p.pop();
        }
    }

    fn push(&mut self, severity: Severity, offset: usize, path: &FieldPath, msg: String) {
        let position = Some(self.spans.line_col(offset));
        self.diagnostics.push((
            offset,
            Diagnostic {
                severity,
                file: self.file.to_string(),
                position,
                path: path.to_string(),
                message: msg,
            },
        ));
    }

    fn error(&mut self, path: &FieldPath, msg: impl Into<String>) {
        let off = self.offset(path);
        self.push(Severity::Error, off, path, msg.into());
    }

    fn warning(&mut self, path: &FieldPath, msg: impl Into<String>) {
        let off = self.offset(path);
        self.push(Severity::Warning, off, path, msg.into());
    }

    /// The value as written, for "found ..." (falls back to the number).
    fn found(&self, path: &FieldPath, v: impl Display) -> String {
        match self.spans.find(path) {
            Some(s) => self.spans.text(s).to_string(),
            None => v.to_string(),
        }
    }

    fn default_used(&mut self, path: &FieldPath, value: impl Display) {
        if !self.spans.contains(path) {
            self.defaults.push(DefaultUsed {
                path: path.to_string(),
                value: value.to_string(),
            });
        }
    }

    fn check(&mut self, ok: bool, path: &FieldPath, expected: &str, v: impl Display) {
        if !ok {
            let found = self.found(path, v);
            self.error(path, format!("expected {expected}, found {found}"));
        }
    }

    fn positive(&mut self, path: &FieldPath, v: f64, what: &str) {
        self.check(
            v > 0.0 && v.is_finite(),
            path,
            &format!("a positive {what}"),
            v,
        );
    }

    fn non_negative(&mut self, path: &FieldPath, v: f64, what: &str) {
        self.check(
            v >= 0.0 && v.is_finite(),
            path,
            &format!("a non-negative {what}"),
            v,
        );
    }

    fn finite(&mut self, path: &FieldPath, v: f64, what: &str) {
        self.check(v.is_finite(), path, &format!("a finite {what}"), v);
    }

    fn finite_vec(&mut self, path: &FieldPath, v: Vec3, what: &str) {
        for (i, x) in v.iter().enumerate() {
            self.finite(&path.index(i), *x, what);
        }
    }

    fn nonzero_vec(&mut self, path: &FieldPath, v: Vec3, what: &str) {
        self.finite_vec(path, v, "component");
        if v.iter().all(|x| x.is_finite()) && norm(v) == 0.0 {
            self.error(path, format!("expected a non-zero {what}, found (0, 0, 0)"));
        }
    }

    fn mesh_file(&mut self, path: &FieldPath, file: &Path, usage: MeshUse) {
        let resolved = lexically_normal(&self.base_dir.join(file));
        if resolved.is_file() {
            if let Some(inspector) = self.meshes
                && let Err(why) = inspector.inspect(&resolved, usage, self.metres_per_unit)
            {
                self.error(
                    path,
                    format!("expected a usable {usage} mesh, but reading it failed: {why}"),
                );
            }
        } else {
            self.error(
                path,
                format!(
                    "expected an existing mesh file (relative to the scene file's directory), \
                     found {:?}, which does not exist",
                    file.display().to_string()
                ),
            );
        }
    }

    fn box_corners(&mut self, path: &FieldPath, lower: Vec3, upper: Vec3) {
        self.finite_vec(&path.field("lower"), lower, "coordinate");
        self.finite_vec(&path.field("upper"), upper, "coordinate");
        for a in 0..3 {
            if upper[a].is_finite() && lower[a].is_finite() && upper[a] <= lower[a] {
                let p = path.field("upper").index(a);
                let found = self.found(&p, upper[a]);
                self.error(
                    &p,
                    format!(
                        "expected a value greater than lower[{a}] = {}, found {found}",
                        lower[a]
                    ),
                );
            }
        }
    }

    pub(crate) fn scene(&mut self, s: &Scene) {
        self.metres_per_unit = s.units.length.metres();
        let r = root();
        self.default_used(&r.field("name"), "(the file name)");
        self.default_used(&r.field("units").field("length"), "Metre");

        // grid
        let g = r.field("grid");
        for a in 0..3 {
            let n = s.grid.cells[a];
            self.check(
                n > 0,
                &g.field("cells").index(a),
                "a positive number of cells",
                n,
            );
        }
        let total = s
            .grid
            .cells
            .iter()
            .try_fold(1usize, |acc, &n| acc.checked_mul(n));
        if total.is_none_or(|t| t > MAX_CELLS) {
            self.error(
                &g.field("cells"),
                format!("expected at most {MAX_CELLS} cells in total"),
            );
        }
        self.box_corners(&g, s.grid.lower, s.grid.upper);

        // boundaries
        for face in Face::ALL {
            let p = r.field("boundaries").field(Boundaries::field_name(face));
            self.default_used(&p, format!("{:?}", s.boundaries.at(face)));
        }

        self.materials(s);
        self.regions(s);
        self.bodies(s);
        self.effects(s);
        self.probes(s);

        // output
        let o = r.field("output");
        for (name, iv) in [
            ("fields", &s.output.fields),
            ("probes", &s.output.probes),
            ("checkpoints", &s.output.checkpoints),
        ] {
            let p = o.field(name);
            self.default_used(&p, format!("{iv:?}"));
            match iv {
                Interval::Every(dt) => {
                    self.positive(&p.newtype_variant("Every"), *dt, "interval in seconds")
                }
                Interval::Count(n) => {
                    self.check(*n > 0, &p.newtype_variant("Count"), "a positive count", n)
                }
                Interval::EveryStep | Interval::Never => {}
            }
            if let Interval::Every(dt) = iv
                && *dt > s.end_time
                && s.end_time > 0.0
            {
                self.warning(
                    &p,
                    format!(
                        "the interval {dt} s is longer than end_time = {} s: only the initial state is written",
                        s.end_time
                    ),
                );
            }
        }

        self.positive(&r.field("end_time"), s.end_time, "end time in seconds");
        self.default_used(&r.field("cfl"), s.cfl);
        self.check(
            s.cfl > 0.0 && s.cfl <= 1.0,
            &r.field("cfl"),
            "a CFL number in (0, 1]",
            s.cfl,
        );

        let n = r.field("numerics");
        self.default_used(&n.field("pressure"), format!("{:?}", s.numerics.pressure));
        self.default_used(&n.field("advection"), format!("{:?}", s.numerics.advection));
        self.default_used(&n.field("mpm_shape"), format!("{:?}", s.numerics.mpm_shape));
        self.default_used(&n.field("flip_blend"), s.numerics.flip_blend);
        self.default_used(
            &n.field("solid_force"),
            format!("{:?}", s.numerics.solid_force),
        );
        self.check(
            (0.0..=1.0).contains(&s.numerics.flip_blend),
            &n.field("flip_blend"),
            "a FLIP fraction in [0, 1]",
            s.numerics.flip_blend,
        );

        if s.regions.is_empty() && s.bodies.is_empty() {
            self.error(
                &r,
                "expected at least one region or body: the scene holds nothing to simulate",
            );
        }
    }

    fn materials(&mut self, s: &Scene) {
        let mp = root().field("materials");
        if s.materials.is_empty() {
            self.error(&mp, "expected at least one material");
        }
        // duplicate names, located at the second key
        let keys = self.spans.map_keys(&mp);
        for (i, (k, span)) in keys.iter().enumerate() {
            if keys[..i].iter().any(|(k0, _)| k0 == k) {
                self.push(
                    Severity::Error,
                    span.start,
                    &mp.key(k),
                    format!("expected unique material names, found {k:?} a second time"),
                );
            }
        }
        let in_use = s.materials_in_use();
        let failure_effect = s.effect_index("Failure").is_some();
        for (name, m) in s.materials.iter() {
            let p = mp.key(name);
            if name.trim().is_empty() {
                self.error(&p, "expected a non-empty material name");
            }
            match m {
                Material::Fluid { eos } => self.eos(&p.variant("Fluid").field("eos"), eos),
                Material::Solid {
                    density,
                    eos,
                    response,
                    failure,
                } => {
                    let v = p.variant("Solid");
                    self.positive(&v.field("density"), *density, "density in kg/m^3");
                    match eos {
                        Some(e) => self.eos(&v.field("eos"), e),
                        None => self.default_used(
                            &v.field("eos"),
                            "linear, with the bulk modulus of the response",
                        ),
                    }
                    self.response(&v.field("response"), response);
                    if let Some(f) = failure {
                        self.failure(&v.field("failure"), f);
                    }
                }
                Material::Plate {
                    density,
                    thickness,
                    layers,
                    layer_placement,
                    response,
                    failure,
                } => {
                    let v = p.variant("Plate");
                    self.positive(&v.field("density"), *density, "density in kg/m^3");
                    self.positive(&v.field("thickness"), *thickness, "thickness");
                    let h = s.grid.spacing();
                    let hmin = h.iter().cloned().fold(f64::INFINITY, f64::min);
                    if thickness.is_finite() && *thickness > hmin && hmin > 0.0 {
                        self.warning(
                            &v.field("thickness"),
                            format!(
                                "thickness {thickness} exceeds the smallest cell size {hmin}: \
                                 plates are meant to be thin compared with the grid"
                            ),
                        );
                    }
                    self.default_used(&v.field("layers"), layers);
                    self.check(
                        (1..=MAX_LAYERS).contains(layers),
                        &v.field("layers"),
                        &format!("a number of layers in 1..={MAX_LAYERS}"),
                        layers,
                    );
                    self.default_used(&v.field("layer_placement"), format!("{layer_placement:?}"));
                    if *layer_placement == LayerPlacement::Lobatto && *layers < 2 {
                        self.error(
                            &v.field("layers"),
                            format!(
                                "expected at least 2 layers with Lobatto placement, found {layers}"
                            ),
                        );
                    }
                    self.response(&v.field("response"), response);
                    if let Some(f) = failure {
                        self.failure(&v.field("failure"), f);
                    }
                }
            }
            if !in_use.contains(&name) {
                let how = match m.class() {
                    MaterialClass::Fluid => "no region fills cells with it",
                    MaterialClass::Solid | MaterialClass::Plate => "no body is made of it",
                };
                self.warning(&p, format!("material {name:?} is not used: {how}"));
            } else if m.failure().is_some() && !failure_effect {
                self.warning(
                    &p,
                    "has a failure model, but effects has no `Failure`: it will not fail",
                );
            }
        }
    }

    fn eos(&mut self, p: &FieldPath, eos: &Eos) {
        match eos {
            Eos::IdealGas { gamma, cv } => {
                let v = p.variant("IdealGas");
                self.check(
                    *gamma > 1.0 && gamma.is_finite(),
                    &v.field("gamma"),
                    "a ratio of specific heats > 1",
                    gamma,
                );
                self.default_used(&v.field("cv"), cv);
                self.positive(&v.field("cv"), *cv, "specific heat in J/(kg K)");
            }
            Eos::StiffenedGas { gamma, p_inf, cv } => {
                let v = p.variant("StiffenedGas");
                self.check(
                    *gamma > 1.0 && gamma.is_finite(),
                    &v.field("gamma"),
                    "a ratio of specific heats > 1",
                    gamma,
                );
                self.non_negative(&v.field("p_inf"), *p_inf, "stiffening pressure in Pa");
                self.default_used(&v.field("cv"), cv);
                self.positive(&v.field("cv"), *cv, "specific heat in J/(kg K)");
            }
            Eos::Tait { rho0, b, n, p0 } => {
                let v = p.variant("Tait");
                self.positive(&v.field("rho0"), *rho0, "reference density in kg/m^3");
                self.positive(&v.field("b"), *b, "Tait pressure constant in Pa");
                self.check(
                    *n >= 1.0 && n.is_finite(),
                    &v.field("n"),
                    "a Tait exponent >= 1",
                    n,
                );
                self.default_used(&v.field("p0"), p0);
                self.finite(&v.field("p0"), *p0, "reference pressure in Pa");
            }
            Eos::MieGruneisen {
                rho0,
                c0,
                s,
                gamma0,
            } => {
                let v = p.variant("MieGruneisen");
                self.positive(&v.field("rho0"), *rho0, "reference density in kg/m^3");
                self.positive(&v.field("c0"), *c0, "bulk sound speed in m/s");
                self.non_negative(&v.field("s"), *s, "Hugoniot slope");
                self.non_negative(&v.field("gamma0"), *gamma0, "Gruneisen coefficient");
            }
            Eos::LinearBulk { rho0, k, p0 } => {
                let v = p.variant("LinearBulk");
                self.positive(&v.field("rho0"), *rho0, "reference density in kg/m^3");
                self.positive(&v.field("k"), *k, "bulk modulus in Pa");
                self.default_used(&v.field("p0"), p0);
                self.finite(&v.field("p0"), *p0, "reference pressure in Pa");
            }
        }
    }

    fn elastic(&mut self, v: &FieldPath, e: f64, nu: f64) {
        self.positive(&v.field("e"), e, "Young's modulus in Pa");
        self.check(
            nu > 0.0 && nu < 0.5,
            &v.field("nu"),
            "a Poisson's ratio in (0, 0.5)",
            nu,
        );
    }

    fn response(&mut self, p: &FieldPath, r: &Response) {
        let v = p.variant(r.name());
        let (e, nu) = r.elastic_constants();
        self.elastic(&v, e, nu);
        match r {
            Response::Elastic { .. } => {}
            Response::J2 {
                yield_stress,
                hardening,
                ..
            } => {
                self.positive(&v.field("yield"), *yield_stress, "yield stress in Pa");
                self.non_negative(&v.field("hardening"), *hardening, "hardening modulus in Pa");
            }
            Response::JohnsonCook {
                a,
                b,
                n,
                c,
                m,
                t_room,
                t_melt,
                eps_dot0,
                ..
            } => {
                self.positive(&v.field("a"), *a, "yield stress A in Pa");
                self.non_negative(&v.field("b"), *b, "hardening coefficient B in Pa");
                self.positive(&v.field("n"), *n, "hardening exponent");
                self.non_negative(&v.field("c"), *c, "strain-rate coefficient");
                self.positive(&v.field("m"), *m, "thermal-softening exponent");
                self.default_used(&v.field("t_room"), t_room);
                self.positive(&v.field("t_room"), *t_room, "room temperature in K");
                if t_melt.is_finite() && t_room.is_finite() && *t_melt <= *t_room {
                    let found = self.found(&v.field("t_melt"), t_melt);
                    self.error(
                        &v.field("t_melt"),
                        format!("expected a melting temperature above t_room = {t_room} K, found {found}"),
                    );
                } else {
                    self.finite(&v.field("t_melt"), *t_melt, "melting temperature in K");
                }
                self.default_used(&v.field("eps_dot0"), eps_dot0);
                self.positive(
                    &v.field("eps_dot0"),
                    *eps_dot0,
                    "reference strain rate in 1/s",
                );
            }
        }
    }

    fn failure(&mut self, p: &FieldPath, f: &FailureModel) {
        match f {
            FailureModel::Softening { strain, over } => {
                let v = p.variant("Softening");
                self.positive(&v.field("strain"), *strain, "failure strain");
                self.positive(&v.field("over"), *over, "softening strain range");
            }
        }
    }

    /// A reference to a material of one class.
    fn material_ref(
        &mut self,
        s: &Scene,
        p: &FieldPath,
        name: &str,
        want: MaterialClass,
        used_as: &str,
    ) {
        match s.materials.get(name) {
            None => {
                let of_class = s
                    .materials
                    .iter()
                    .filter(|(_, m)| m.class() == want)
                    .map(|(n, _)| n);
                self.error(
                    p,
                    format!(
                        "unknown material {name:?}; expected one of the {} materials: {}",
                        want.to_string().to_lowercase(),
                        quoted_list(of_class)
                    ),
                );
            }
            Some(m) if m.class() != want => {
                self.error(
                    p,
                    format!(
                        "expected a {want} material {used_as}, found {name:?}, which is a {}",
                        m.class()
                    ),
                );
            }
            Some(_) => {}
        }
    }

    fn regions(&mut self, s: &Scene) {
        let rp = root().field("regions");
        for (i, reg) in s.regions.iter().enumerate() {
            let p = rp.index(i);
            // shape
            let sp = p.field("shape");
            if i == 0 && reg.shape != RegionShape::Everywhere {
                self.error(
                    &sp,
                    format!(
                        "expected `Everywhere` for the first region, so that every cell holds fluid, found `{}`",
                        reg.shape.name()
                    ),
                );
            }
            match &reg.shape {
                RegionShape::Everywhere => {}
                RegionShape::Box { lower, upper } => {
                    self.box_corners(&sp.variant("Box"), *lower, *upper)
                }
                RegionShape::Sphere { center, radius } => {
                    let v = sp.variant("Sphere");
                    self.finite_vec(&v.field("center"), *center, "coordinate");
                    self.positive(&v.field("radius"), *radius, "radius");
                }
                RegionShape::Cylinder {
                    base,
                    axis,
                    radius,
                    length,
                } => {
                    let v = sp.variant("Cylinder");
                    self.finite_vec(&v.field("base"), *base, "coordinate");
                    self.nonzero_vec(&v.field("axis"), *axis, "axis direction");
                    self.positive(&v.field("radius"), *radius, "radius");
                    self.positive(&v.field("length"), *length, "length");
                }
                RegionShape::HalfSpace { point, normal } => {
                    let v = sp.variant("HalfSpace");
                    self.finite_vec(&v.field("point"), *point, "coordinate");
                    self.nonzero_vec(&v.field("normal"), *normal, "normal");
                }
                RegionShape::Mesh { file } => {
                    self.mesh_file(&sp.variant("Mesh").field("file"), file, MeshUse::Region)
                }
            }
            // fill
            let fp = p.field("fill");
            let mut single: Option<&str> = None;
            match &reg.fill {
                Fill::Material(name) => {
                    let np = fp.newtype_variant("Material");
                    self.material_ref(s, &np, name, MaterialClass::Fluid, "to fill a region");
                    single = Some(name);
                }
                Fill::Fractions(map) => {
                    let v = fp.newtype_variant("Fractions");
                    if map.is_empty() {
                        self.error(
                            &v,
                            "expected at least one material with its volume fraction",
                        );
                    }
                    let keys = self.spans.map_keys(&v);
                    for (j, (k, span)) in keys.iter().enumerate() {
                        if keys[..j].iter().any(|(k0, _)| k0 == k) {
                            self.push(
                                Severity::Error,
                                span.start,
                                &v.key(k),
                                format!("expected each material once, found {k:?} a second time"),
                            );
                        }
                    }
                    let mut sum = 0.0;
                    for (name, f) in map.iter() {
                        let kp = v.key(name);
                        self.material_ref(s, &kp, name, MaterialClass::Fluid, "in a mixture");
                        self.check(
                            (0.0..=1.0).contains(f),
                            &kp,
                            "a volume fraction in [0, 1]",
                            f,
                        );
                        sum += f;
                    }
                    if !map.is_empty() && (sum - 1.0).abs() > FRACTION_SUM_TOLERANCE {
                        self.error(
                            &fp,
                            format!(
                                "expected volume fractions summing to 1 (within {FRACTION_SUM_TOLERANCE:e}), found a sum of {}",
                                round_sig(sum, 12)
                            ),
                        );
                    }
                    let nonzero: Vec<&str> = map
                        .iter()
                        .filter(|(_, f)| **f > 0.0)
                        .map(|(n, _)| n)
                        .collect();
                    if nonzero.len() == 1 {
                        single = Some(nonzero[0]);
                    }
                }
            }
            // state
            self.default_used(&p.field("pressure"), reg.pressure);
            self.finite(&p.field("pressure"), reg.pressure, "pressure in Pa");
            for (name, _) in reg.fill.fractions() {
                let floor = match s.materials.get(name) {
                    Some(Material::Fluid {
                        eos: Eos::IdealGas { .. },
                    }) => Some(0.0),
                    Some(Material::Fluid {
                        eos: Eos::StiffenedGas { p_inf, .. },
                    }) => Some(-p_inf),
                    _ => None,
                };
                if let Some(floor) = floor
                    && reg.pressure.is_finite()
                    && reg.pressure <= floor
                {
                    let found = self.found(&p.field("pressure"), reg.pressure);
                    self.error(
                        &p.field("pressure"),
                        format!("expected a pressure above {floor} Pa for the gas {name:?}, found {found}"),
                    );
                }
            }
            self.default_used(&p.field("velocity"), fmt_vec(reg.velocity));
            self.finite_vec(&p.field("velocity"), reg.velocity, "velocity component");
            self.default_used(&p.field("temperature"), reg.temperature);
            self.positive(&p.field("temperature"), reg.temperature, "temperature in K");
            match reg.density {
                None => self.default_used(&p.field("density"), "from the equation of state"),
                Some(rho) => {
                    self.positive(&p.field("density"), rho, "density in kg/m^3");
                    if single.is_none() {
                        self.error(
                            &p.field("density"),
                            "expected a fill of a single material when a density is given \
                             (a mixture takes each density from its equation of state)",
                        );
                    }
                }
            }
        }
    }

    fn bodies(&mut self, s: &Scene) {
        let bp = root().field("bodies");
        for (i, b) in s.bodies.iter().enumerate() {
            let p = bp.index(i);
            let v = p.variant(b.kind());
            let (want, ppc) = match b {
                Body::Solid {
                    points_per_cell, ..
                } => (MaterialClass::Solid, *points_per_cell),
                Body::Plate {
                    points_per_cell, ..
                } => (MaterialClass::Plate, *points_per_cell),
            };
            let used_as = if want == MaterialClass::Solid {
                "for a Solid body"
            } else {
                "for a Plate body"
            };
            self.material_ref(s, &v.field("material"), b.material(), want, used_as);
            self.default_used(
                &v.field("name"),
                format!("{:?} (the material's name)", b.material()),
            );
            if let Some(j) = s.bodies[..i].iter().position(|o| o.name() == b.name()) {
                let at = if self.spans.contains(&v.field("name")) {
                    v.field("name")
                } else {
                    v.field("material")
                };
                self.error(
                    &at,
                    format!(
                        "expected a unique body name, found {:?}, the name of bodies[{j}] too; give one of them a `name`",
                        b.name()
                    ),
                );
            }
            self.default_used(&v.field("velocity"), fmt_vec(b.velocity()));
            self.finite_vec(&v.field("velocity"), b.velocity(), "velocity component");
            self.default_used(&v.field("points_per_cell"), ppc);
            self.check(
                (1..=MAX_POINTS_PER_CELL).contains(&ppc),
                &v.field("points_per_cell"),
                &format!("points per cell and axis in 1..={MAX_POINTS_PER_CELL}"),
                ppc,
            );
            if let Body::Plate { supports, .. } = b {
                for (k, sup) in supports.iter().enumerate() {
                    if let Some(j) = supports[..k].iter().position(|o| o.face == sup.face) {
                        self.error(
                            &v.field("supports").index(k).field("face"),
                            format!(
                                "expected each face at most once, found {}, also supports[{j}]",
                                sup.face
                            ),
                        );
                    }
                }
            }
            let bounds = match b {
                Body::Solid { shape, .. } => self.solid_shape(&v.field("shape"), shape),
                Body::Plate { surface, .. } => self.plate_surface(s, &v.field("surface"), surface),
            };
            if let Some((lo, hi)) = bounds {
                self.inside_domain(s, &v, lo, hi);
            }
        }
    }

    /// Warns when a body leaves the grid through a face that is not a symmetry plane
    /// (crossing a symmetry plane is how a symmetric model is cut).
    fn inside_domain(&mut self, s: &Scene, p: &FieldPath, lo: Vec3, hi: Vec3) {
        let g = &s.grid;
        for face in Face::ALL {
            let a = face.axis();
            let out = if face.is_upper() {
                hi[a] > g.upper[a]
            } else {
                lo[a] < g.lower[a]
            };
            let kind = s.boundaries.at(face);
            if out && kind != crate::domain::BoundaryKind::Symmetry {
                self.warning(
                    p,
                    format!(
                        "extends outside the grid across the {face} face ({kind:?}); points outside are dropped"
                    ),
                );
            }
        }
    }

    fn solid_shape(&mut self, p: &FieldPath, shape: &SolidShape) -> Option<(Vec3, Vec3)> {
        let v = p.variant(shape.name());
        match shape {
            SolidShape::Box { lower, upper } => {
                self.box_corners(&v, *lower, *upper);
                Some((*lower, *upper))
            }
            SolidShape::Sphere { center, radius } => {
                self.finite_vec(&v.field("center"), *center, "coordinate");
                self.positive(&v.field("radius"), *radius, "radius");
                Some((center.map(|c| c - radius), center.map(|c| c + radius)))
            }
            SolidShape::Cylinder {
                base,
                axis,
                radius,
                length,
            } => {
                self.finite_vec(&v.field("base"), *base, "coordinate");
                self.nonzero_vec(&v.field("axis"), *axis, "axis direction");
                self.positive(&v.field("radius"), *radius, "radius");
                self.positive(&v.field("length"), *length, "length");
                segment_bounds(*base, *axis, *length, *radius)
            }
            SolidShape::Projectile {
                nose_at,
                heading,
                radius,
                length,
                nose,
            } => {
                self.finite_vec(&v.field("nose_at"), *nose_at, "coordinate");
                self.nonzero_vec(&v.field("heading"), *heading, "heading direction");
                self.positive(&v.field("radius"), *radius, "radius");
                self.positive(&v.field("length"), *length, "length");
                if let Nose::Ogive { length: ol } = nose {
                    let op = v.field("nose").variant("Ogive").field("length");
                    self.check(
                        *ol > 0.0 && *ol <= *length,
                        &op,
                        &format!("an ogive length in (0, {length}] (the projectile's length)"),
                        ol,
                    );
                }
                segment_bounds(*nose_at, heading.map(|h| -h), *length, *radius)
            }
            SolidShape::Mesh { file } => {
                self.mesh_file(&v.field("file"), file, MeshUse::Solid);
                None
            }
        }
    }

    fn plate_surface(
        &mut self,
        s: &Scene,
        p: &FieldPath,
        surface: &PlateSurface,
    ) -> Option<(Vec3, Vec3)> {
        let v = p.variant(surface.name());
        match surface {
            PlateSurface::Rectangle {
                corner,
                edge_u,
                edge_v,
            } => {
                self.finite_vec(&v.field("corner"), *corner, "coordinate");
                self.nonzero_vec(&v.field("edge_u"), *edge_u, "edge");
                self.nonzero_vec(&v.field("edge_v"), *edge_v, "edge");
                let (nu, nv) = (norm(*edge_u), norm(*edge_v));
                if nu > 0.0 && nv > 0.0 && dot(*edge_u, *edge_v).abs() > 1e-9 * nu * nv {
                    self.error(
                        &v.field("edge_v"),
                        format!(
                            "expected an edge perpendicular to edge_u = {}, found {}",
                            fmt_vec(*edge_u),
                            self.found(&v.field("edge_v"), fmt_vec(*edge_v))
                        ),
                    );
                }
                let pts = [
                    *corner,
                    add(*corner, *edge_u),
                    add(*corner, *edge_v),
                    add(add(*corner, *edge_u), *edge_v),
                ];
                let lo =
                    std::array::from_fn(|a| pts.iter().map(|q| q[a]).fold(f64::INFINITY, f64::min));
                let hi = std::array::from_fn(|a| {
                    pts.iter().map(|q| q[a]).fold(f64::NEG_INFINITY, f64::max)
                });
                Some((lo, hi))
            }
            PlateSurface::OpenBox {
                lower,
                upper,
                walls,
            } => {
                self.box_corners(&v, *lower, *upper);
                let wp = v.field("walls");
                self.default_used(&wp, "all six faces");
                if walls.is_empty() {
                    self.error(&wp, "expected at least one wall");
                }
                for (j, w) in walls.iter().enumerate() {
                    let p = wp.index(j);
                    if let Some(k) = walls[..j].iter().position(|o| o.face == w.face) {
                        self.error(
                            &p.field("face"),
                            format!(
                                "expected each face once, found {} again (walls[{k}] is on it)",
                                w.face
                            ),
                        );
                    }
                    if let Some(t) = w.thickness {
                        self.positive(&p.field("thickness"), t, "wall thickness");
                    }
                    if let Some(m) = &w.material {
                        self.material_ref(
                            s,
                            &p.field("material"),
                            m,
                            MaterialClass::Plate,
                            "for a wall",
                        );
                    }
                }
                Some((*lower, *upper))
            }
            PlateSurface::Mesh { file } => {
                self.mesh_file(&v.field("file"), file, MeshUse::Plate);
                None
            }
        }
    }

    fn effects(&mut self, s: &Scene) {
        let ep = root().field("effects");
        let n_materials = s.materials_in_use().len();
        let has_plates = s.bodies.iter().any(|b| matches!(b, Body::Plate { .. }));
        for (i, e) in s.effects.iter().enumerate() {
            let p = ep.index(i);
            if let Some(j) = s.effects[..i].iter().position(|o| o.name() == e.name()) {
                self.error(
                    &p,
                    format!(
                        "expected at most one {} effect, found a second (effects[{j}] is one)",
                        e.name()
                    ),
                );
            }
            if matches!(e, Effect::Viscosity(_) | Effect::Cavitation(_))
                && s.fluids_in_use().is_empty()
            {
                self.warning(
                    &p,
                    format!(
                        "{} acts on fluids, but no region holds one: it has no effect",
                        e.name()
                    ),
                );
            }
            match e {
                Effect::MomentumExchange(x) => {
                    if let Exchange::Finite(k) = x {
                        let kp = p
                            .newtype_variant("MomentumExchange")
                            .newtype_variant("Finite");
                        self.positive(&kp, *k, "exchange coefficient in kg/(m^3 s)");
                    }
                    if n_materials < 2 {
                        self.warning(&p, "only one material is in use: there is nothing to exchange momentum with");
                    }
                }
                Effect::Viscosity(mu) => self.positive(
                    &p.newtype_variant("Viscosity"),
                    *mu,
                    "dynamic viscosity in Pa s",
                ),
                Effect::Gravity(g) => {
                    self.finite_vec(&p.newtype_variant("Gravity"), *g, "acceleration component")
                }
                Effect::Cavitation(pc) => self.finite(
                    &p.newtype_variant("Cavitation"),
                    *pc,
                    "cavitation pressure in Pa",
                ),
                Effect::RotaryInertiaScaling(f) => {
                    let fp = p.newtype_variant("RotaryInertiaScaling");
                    self.check(*f >= 1.0 && f.is_finite(), &fp, "a scaling factor >= 1", f);
                    if !has_plates {
                        self.error(
                            &p,
                            "expected a Plate body for RotaryInertiaScaling, found none",
                        );
                    }
                    if let Some(j) = s.effect_index("PlateSubcycling") {
                        self.error(
                            &p,
                            format!("expected one plate time-step remedy, found RotaryInertiaScaling and PlateSubcycling (effects[{j}])"),
                        );
                    }
                }
                Effect::PlateSubcycling => {
                    if !has_plates {
                        self.error(&p, "expected a Plate body for PlateSubcycling, found none");
                    }
                }
                Effect::Failure => {
                    let any = s
                        .lagrangian_materials_in_use()
                        .iter()
                        .any(|n| s.materials.get(n).is_some_and(|m| m.failure().is_some()));
                    if !any {
                        self.error(
                            &p,
                            "expected a Solid or Plate material in use with a `failure` model, found none",
                        );
                    }
                }
                Effect::Thermal => {}
            }
        }
        if n_materials > 1 && s.momentum_exchange().is_none() {
            self.defaults.push(DefaultUsed {
                path: "effects".to_string(),
                value: "MomentumExchange(Infinite) (more than one material is in use)".to_string(),
            });
        }
    }

    fn probes(&mut self, s: &Scene) {
        let pp = root().field("probes");
        let plates: Vec<&str> = s
            .bodies
            .iter()
            .filter(|b| matches!(b, Body::Plate { .. }))
            .map(|b| b.name())
            .collect();
        let mut names: Vec<String> = Vec::new();
        for (i, pr) in s.probes.iter().enumerate() {
            let v = pp.index(i).variant(pr.kind());
            let name = pr
                .written_name()
                .map_or_else(|| pr.default_name(i), str::to_string);
            self.default_used(&v.field("name"), format!("{name:?}"));
            if let Some(j) = names.iter().position(|n| *n == name) {
                self.error(
                    &v.field("name"),
                    format!(
                        "expected a unique probe name, found {name:?}, the name of probes[{j}] too"
                    ),
                );
            }
            names.push(name);
            let pos_field = if matches!(pr, Probe::Pressure { .. }) {
                "at"
            } else {
                "near"
            };
            let pos = pr.position();
            self.finite_vec(&v.field(pos_field), pos, "coordinate");
            let g = &s.grid;
            let grid_ok = (0..3).all(|a| g.upper[a] > g.lower[a]);
            if grid_ok
                && pos.iter().all(|x| x.is_finite())
                && (0..3).any(|a| pos[a] < g.lower[a] || pos[a] > g.upper[a])
            {
                let found = self.found(&v.field(pos_field), fmt_vec(pos));
                self.error(
                    &v.field(pos_field),
                    format!(
                        "expected a point inside the grid {} .. {}, found {found}",
                        fmt_vec(g.lower),
                        fmt_vec(g.upper)
                    ),
                );
            }
            if let Some(plate) = pr.plate()
                && !plates.contains(&plate)
            {
                let what = if s.bodies.iter().any(|b| b.name() == plate) {
                    format!("found {plate:?}, which is a Solid body")
                } else {
                    format!("found {plate:?}, which is no body's name")
                };
                self.error(
                    &v.field("plate"),
                    format!(
                        "expected the name of a Plate body ({}), {what}",
                        quoted_list(plates.iter().copied())
                    ),
                );
            }
        }
    }
}

fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// Bounds of a capsule-like envelope of a cylinder from `base` along `axis` for `length`.
fn segment_bounds(base: Vec3, axis: Vec3, length: f64, radius: f64) -> Option<(Vec3, Vec3)> {
    let n = norm(axis);
    if !(n > 0.0 && length.is_finite() && radius.is_finite()) {
        return None;
    }
    let tip: Vec3 = std::array::from_fn(|a| base[a] + axis[a] / n * length);
    let lo = std::array::from_fn(|a| {
        let e = radius * (1.0 - (axis[a] / n).powi(2)).max(0.0).sqrt();
        base[a].min(tip[a]) - e
    });
    let hi = std::array::from_fn(|a| {
        let e = radius * (1.0 - (axis[a] / n).powi(2)).max(0.0).sqrt();
        base[a].max(tip[a]) + e
    });
    Some((lo, hi))
}

/// `x` rounded to `digits` significant digits (for messages and snapshots).
pub fn round_sig(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let mag = x.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits - 1 - mag);
    (x * scale).round() / scale
}

#[cfg(test)]
mod mesh_inspector_tests {
    use super::{MeshInspector, MeshUse};
    use std::cell::RefCell;
    use std::path::{Path, PathBuf};

    /// Records what it was asked and rejects every volume mesh.
    struct Recorder(RefCell<Vec<(PathBuf, MeshUse, f64)>>);

    impl MeshInspector for Recorder {
        fn inspect(&self, file: &Path, usage: MeshUse, m: f64) -> Result<(), String> {
            self.0.borrow_mut().push((file.to_path_buf(), usage, m));
            if usage.needs_closed_surface() {
                Err("cube.stl:3: not closed".into())
            } else {
                Ok(())
            }
        }
    }

    #[test]
    fn inspector_errors_are_located_at_the_file_field() {
        let dir = std::env::temp_dir().join(format!("hydroram-scene-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("cube.stl"), "solid c\nendsolid c\n").unwrap();
        let src = r#"(
    units: (length: Millimetre),
    grid: (lower: (0.0, 0.0, 0.0), upper: (1.0, 1.0, 1.0), cells: (4, 4, 4)),
    materials: { "air": Fluid(eos: IdealGas(gamma: 1.4)) },
    regions: [
        (shape: Everywhere, fill: Material("air")),
        (shape: Mesh(file: "cube.stl"), fill: Material("air")),
    ],
    end_time: 1e-3,
)"#;
        let rec = Recorder(RefCell::new(Vec::new()));
        let err = crate::load_str_with_meshes(src, "t.ron", &dir, Some(&rec)).unwrap_err();
        let calls = rec.0.borrow();
        assert_eq!(calls.len(), 1);
        assert_eq!(calls[0].0, dir.join("cube.stl"));
        assert_eq!(calls[0].1, MeshUse::Region);
        assert_eq!(calls[0].2, 1e-3);
        let d = &err.diagnostics[0];
        assert_eq!(d.path, "regions[1].shape.Mesh.file");
        assert_eq!(d.position, Some((7, 28)));
        assert!(d.message.contains("cube.stl:3: not closed"), "{d}");
    }
}

#[cfg(test)]
mod path_tests {
    use super::lexically_normal;
    use std::path::Path;

    #[test]
    fn parent_components_fold_lexically() {
        let n = |s: &str| lexically_normal(Path::new(s)).display().to_string();
        assert_eq!(
            n("fixtures/scenes/invalid/../../meshes/a.stl"),
            "fixtures/meshes/a.stl"
        );
        assert_eq!(n("./meshes/./a.stl"), "meshes/a.stl");
        assert_eq!(n("../a.stl"), "../a.stl");
        assert_eq!(n("a/.."), ".");
    }
}
