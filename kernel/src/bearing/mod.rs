//! The bearing: geometry, supplies and formulations, and its steady and
//! transient solve entry points.
//!
//! * [`solution`]: the film integrals engineers look at ([`SteadySolution`]).
//! * `film_setup`: one solve's data on caller memory, and the journal
//!   position as the border of a prescribed load ([`crate::coupled`]).
//! * [`nested`]: the cold start of a steady solve from a coarser grid's
//!   solution (nested iteration).
//!
//! A solve fills the gap (rigid gap, then the asperity model's contact
//! pressure and deformed gap), builds the dimensionless [`crate::film::FilmProblem`] with
//! its face cache and node mask, hands it to the cavitation model (with the
//! load balance as a border for a prescribed load), and integrates.
//! Transient steps are the [`crate::stepper`]'s.

pub(crate) mod film_setup;
mod monolithic;
pub mod nested;
mod partitioned;
pub mod solution;

pub use solution::{CAVITATED_THRESHOLD, SteadySolution};

use crate::coupled::{BorderedFilm, CoupledReport};
use crate::elastic::{Elastic, ModalState};
use crate::error::{InputField, KernelError, check_len};
use crate::film::{
    AverageFlow, ElasticCoupling, FACE_CACHE_PER_NODE, FilmFields, SolverSettings, TimeTerm,
};
use crate::flow_factors::FlowFactors;
use crate::gap::{BoreProfile, Clearance};
use crate::grid::{AxialBoundary, Grid};
use crate::memory::{MemReq, Memory};
use crate::models::{AsperityModel, CavitationModel, NoContact};
use crate::scalar::{Real, cst};
use crate::supply::{Supplies, SupplyRegion, SupplyShape, push_supply};
use film_setup::{FilmSetup, elastic_field};
use monolithic::monolithic_memory;

/// Result of the prescribed-load problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium<T> {
    /// The film solution at the equilibrium position.
    pub solution: SteadySolution<T>,
    /// The load balance's report (iterations, film solves, factorisations,
    /// final relative load residual).
    pub balance: CoupledReport<T>,
}

/// Bearing data in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingSpec<T> {
    /// Bore diameter `D`, m.
    pub diameter: T,
    /// Bearing length (width) `L`, m.
    pub length: T,
    /// Radial clearance and its thermal change.
    pub clearance: Clearance<T>,
    /// Bore profile.
    pub profile: BoreProfile<T>,
    /// Lubricant dynamic viscosity `μ`, Pa s.
    pub viscosity: T,
    /// Ambient pressure at the axial edges, Pa (relative to the cavitation pressure).
    pub ambient_pressure: T,
}

/// A supply region in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SupplySpec<T> {
    /// Flooded axial groove line over the full length.
    AxialGroove {
        /// Shell angle, rad.
        angle: T,
        /// Supply pressure, Pa.
        pressure: T,
    },
    /// Circular hole.
    Hole {
        /// Shell angle of the centre, rad.
        angle: T,
        /// Axial position of the centre, m (0 = mid-plane).
        z: T,
        /// Hole diameter, m.
        diameter: T,
        /// Supply pressure, Pa.
        pressure: T,
    },
}

impl<T: Real> SupplySpec<T> {
    /// The region on the dimensionless grid of a bore of `radius` (m), pressure still in Pa.
    pub fn region(&self, radius: T) -> SupplyRegion<T> {
        match *self {
            Self::AxialGroove { angle, pressure } => SupplyRegion {
                shape: SupplyShape::AxialGroove { angle },
                pressure,
            },
            Self::Hole {
                angle,
                z,
                diameter,
                pressure,
            } => SupplyRegion {
                shape: SupplyShape::Hole {
                    angle,
                    zeta: z / radius,
                    radius: diameter * cst(0.5) / radius,
                },
                pressure,
            },
        }
    }
}

/// What shears the cavitated part of the film.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CavitatedShear {
    /// Couette shear scaled by the film content `θ_f` (the liquid striations
    /// carry it): the default.
    #[default]
    ScaledByContent,
    /// Full-film Couette shear over the whole surface, cavitated zone
    /// included, as Raimondi & Boyd (1958) take it.
    FullFilm,
}

/// Friction settings of a bearing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionSpec<T> {
    /// Boundary friction coefficient `μ_b` of asperity contact (`τ_asp = μ_b p_asp`).
    pub boundary_coefficient: T,
    /// Shear in the cavitated zone.
    pub cavitated_shear: CavitatedShear,
}

impl<T: Real> Default for FrictionSpec<T> {
    /// `μ_b = 0.1` (a typical boundary coefficient of steel on bearing metal
    /// in oil; seed 001 uses 0.09) and content-scaled cavitated shear.
    fn default() -> Self {
        Self {
            boundary_coefficient: cst(0.1),
            cavitated_shear: CavitatedShear::ScaledByContent,
        }
    }
}

/// Speeds of one operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint<T> {
    /// Angular speed of the journal relative to the bore, rad/s (`U = R ω`).
    pub journal_speed: T,
    /// Reference speed `ω_ref` of the non-dimensionalisation, rad/s (positive).
    pub reference_speed: T,
}

impl<T: Real> OperatingPoint<T> {
    /// A steady point at journal speed `omega` (rad/s); `ω_ref = |ω|`, or
    /// 1 rad/s for a journal at rest.
    pub fn steady(omega: T) -> Self {
        let reference_speed = if omega == T::zero() {
            T::one()
        } else {
            omega.abs()
        };
        Self {
            journal_speed: omega,
            reference_speed,
        }
    }

    pub(crate) fn validate(&self) -> Result<(), KernelError> {
        if self.journal_speed.is_finite()
            && self.reference_speed > T::zero()
            && self.reference_speed.is_finite()
        {
            Ok(())
        } else {
            Err(KernelError::InvalidInput {
                field: InputField::Speed,
            })
        }
    }
}

/// Caller-owned film state of a bearing, dimensionless (`P = p/p_ref`, `H = h/c`).
#[derive(Debug)]
pub struct FilmState<'a, T> {
    /// Pressure per node; on entry the initial guess.
    pub pressure: &'a mut [T],
    /// Void fraction per node; on entry the initial guess.
    pub void_fraction: &'a mut [T],
    /// Gap per node as the film sees it (written by the solve).
    pub gap: &'a mut [T],
    /// Asperity contact pressure per node, Pa (written by the solve).
    pub asperity_pressure: &'a mut [T],
    /// Elastic deflection `C (p + p_asp)` per node, m, without the offset
    /// ([`crate::elastic`]); on entry the start of the elastic iteration,
    /// written by the solve (zero for a rigid bore).
    pub deflection: &'a mut [T],
}

/// A bearing with its formulations: `C` cavitation, `A` asperity contact.
///
/// Damage laws are not part of the bearing: they observe the committed
/// steps of a [`crate::stepper::Stepper`] ([`crate::damage`]).
#[derive(Debug, Clone)]
pub struct Bearing<T, C, A = NoContact> {
    grid: Grid<T>,
    spec: BearingSpec<T>,
    radius: T,
    clearance: T,
    /// Supply regions with their pressures in Pa (scaled per operating point).
    supplies: Supplies<T>,
    settings: SolverSettings<T>,
    friction: FrictionSpec<T>,
    /// Composite roughness (m) and flow factors of the average Reynolds equation.
    roughness: Option<(T, FlowFactors<T>)>,
    cavitation: C,
    asperity: A,
}

impl<T: Real, C: CavitationModel<T>, A: AsperityModel<T>> Bearing<T, C, A> {
    /// Builds a bearing on an `n_theta × n_z` grid.
    ///
    /// # Errors
    /// [`KernelError::InvalidInput`] naming the first bad input (grid sizes,
    /// diameter, length, clearance, viscosity, profile, a supply, settings);
    /// [`KernelError::CapacityExceeded`] for too many supplies.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        spec: BearingSpec<T>,
        n_theta: usize,
        n_z: usize,
        axial: AxialBoundary,
        supplies: &[SupplySpec<T>],
        settings: SolverSettings<T>,
        cavitation: C,
        asperity: A,
    ) -> Result<Self, KernelError> {
        let bad = |field| Err(KernelError::InvalidInput { field });
        if !(spec.diameter > T::zero() && spec.diameter.is_finite()) {
            return bad(InputField::Diameter);
        }
        if !(spec.length > T::zero() && spec.length.is_finite()) {
            return bad(InputField::Length);
        }
        let radius = spec.diameter * cst(0.5);
        let clearance = spec.clearance.operating(radius)?;
        if !(spec.viscosity > T::zero() && spec.viscosity.is_finite()) {
            return bad(InputField::Viscosity);
        }
        if !(spec.ambient_pressure >= T::zero() && spec.ambient_pressure.is_finite()) {
            return bad(InputField::AmbientPressure);
        }
        spec.profile.validate()?;
        settings.validate()?;
        let grid = Grid::new(n_theta, n_z, spec.length / radius, axial)?;
        let mut list = Supplies::new();
        for spec in supplies {
            push_supply(&mut list, spec.region(radius))?;
        }
        Ok(Self {
            grid,
            spec,
            radius,
            clearance,
            supplies: list,
            settings,
            friction: FrictionSpec::default(),
            roughness: None,
            cavitation,
            asperity,
        })
    }

    /// The same bearing with friction settings `friction`.
    ///
    /// # Errors
    /// [`InputField::Friction`] if `μ_b` is negative or not finite.
    pub fn with_friction(mut self, friction: FrictionSpec<T>) -> Result<Self, KernelError> {
        let mu_b = friction.boundary_coefficient;
        if !(mu_b >= T::zero() && mu_b.is_finite()) {
            return Err(KernelError::InvalidInput {
                field: InputField::Friction,
            });
        }
        self.friction = friction;
        Ok(self)
    }

    /// The friction settings.
    pub fn friction(&self) -> &FrictionSpec<T> {
        &self.friction
    }

    /// The same bearing solved with the average Reynolds equation for rough
    /// surfaces of composite RMS roughness `sigma` (m) and flow factors
    /// `factors` (see [`crate::film`]); friction then uses the shear-stress
    /// factors `τ = μU/h (φ_f − φ_fs) + φ_fp (h/2) ∂p/∂x`.
    ///
    /// # Errors
    /// [`InputField::Roughness`] if `sigma` is not positive and finite.
    pub fn with_average_flow(
        mut self,
        sigma: T,
        factors: FlowFactors<T>,
    ) -> Result<Self, KernelError> {
        if !(sigma > T::zero() && sigma.is_finite()) {
            return Err(KernelError::InvalidInput {
                field: InputField::Roughness,
            });
        }
        self.roughness = Some((sigma, factors));
        Ok(self)
    }

    /// The average-flow data in the kernel's scaling (`σ̃ = σ/c`), if any.
    pub fn average_flow(&self) -> Option<AverageFlow<T>> {
        self.roughness.map(|(sigma, factors)| AverageFlow {
            sigma: sigma / self.clearance,
            factors,
        })
    }

    /// The film grid.
    pub fn grid(&self) -> &Grid<T> {
        &self.grid
    }

    /// Operating radial clearance `c_op`, m.
    pub fn clearance(&self) -> T {
        self.clearance
    }

    /// Bearing radius `R`, m.
    pub fn radius(&self) -> T {
        self.radius
    }

    /// The SI bearing data.
    pub fn spec(&self) -> &BearingSpec<T> {
        &self.spec
    }

    /// The cavitation model.
    pub fn cavitation(&self) -> &C {
        &self.cavitation
    }

    /// The asperity model.
    pub fn asperity(&self) -> &A {
        &self.asperity
    }

    /// Pressure scale `p_ref = μ ω_ref (R/c)²`, Pa.
    pub fn pressure_scale(&self, op: &OperatingPoint<T>) -> T {
        let rc = self.radius / self.clearance;
        self.spec.viscosity * op.reference_speed * rc * rc
    }

    /// Memory [`Bearing::solve_position`] and [`Bearing::solve_load`] need:
    /// the cavitation model's (for a bordered solve), the face cache (`6 N`),
    /// the gap law's slopes (`N`), its column table (`N`) and the node mask
    /// (`N` flags).
    pub fn memory(&self) -> MemReq {
        self.memory_with(&Elastic::RIGID)
    }

    /// Memory of the solves with elastic inputs `elastic`
    /// ([`Bearing::solve_position_with`], [`Bearing::solve_load_with`]):
    /// [`Bearing::memory`] and [`Elastic::memory`].
    pub fn memory_with(&self, elastic: &Elastic<'_, T>) -> MemReq {
        let n = self.grid.len();
        let m = elastic.compliance.modes();
        let rigid = self
            .cavitation
            .coupled_memory(&self.grid, 2)
            .and(setup_memory(n))
            .and(elastic.memory(n));
        let own = if C::WIDE_BORDER
            && m > 0
            && self.settings.elastic_coupling == ElasticCoupling::Monolithic
        {
            // The saved start stays while the monolithic solve or the
            // partitioned fallback runs.
            let wide = self.cavitation.coupled_memory(&self.grid, 2 + m);
            monolithic_memory(&self.grid, m).and(wide.either(rigid))
        } else {
            rigid
        };
        own.either(self.nested_memory(elastic))
    }

    /// Solves the steady film for a prescribed journal displacement (m).
    ///
    /// # Errors
    /// [`InputField::Eccentricity`] for `ε ≥ 1` or a non-finite displacement,
    /// [`InputField::Speed`] for a bad operating point, buffer errors, and the
    /// cavitation model's errors.
    pub fn solve_position(
        &self,
        op: &OperatingPoint<T>,
        displacement: [T; 2],
        state: &mut FilmState<'_, T>,
        memory: &mut Memory<'_, T>,
    ) -> Result<SteadySolution<T>, KernelError> {
        self.solve_position_with(op, displacement, &Elastic::RIGID, state, memory)
            .map(|e| e.solution)
    }

    /// [`Bearing::solve_position`] with elastic inputs `elastic` (memory
    /// [`Bearing::memory_with`]); the report counts the elastic iterations.
    ///
    /// # Errors
    /// As [`Bearing::solve_position`]; [`Elastic::validate`]'s errors and
    /// [`KernelError::NotConverged`] (`Solver::Elastic`).
    pub fn solve_position_with(
        &self,
        op: &OperatingPoint<T>,
        displacement: [T; 2],
        elastic: &Elastic<'_, T>,
        state: &mut FilmState<'_, T>,
        memory: &mut Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        self.solve_steady(op, displacement, None, elastic, state, memory)
    }

    /// Finds the journal displacement at which the film (and asperity
    /// contact) carries `load` (N, the force on the bore), starting from
    /// displacement `start` (m), with the film and the position solved
    /// together ([`crate::coupled`]; `SolverSettings::load_balance`).
    ///
    /// Converges when `|W(e) − W_target| ≤ max(load_tolerance |W_target|,
    /// 10 · tolerance · p_ref L D)` ([`SolverSettings`]): the second term is
    /// the precision of the film solve itself, which bounds what a light
    /// load can reach.
    ///
    /// # Errors
    /// [`InputField::Load`] for a zero or non-finite load,
    /// [`KernelError::NotConverged`] (`solver = Solver::LoadBalance` or
    /// `Solver::Film`), and the errors of [`Bearing::solve_position`].
    pub fn solve_load(
        &self,
        op: &OperatingPoint<T>,
        load: [T; 2],
        start: [T; 2],
        state: &mut FilmState<'_, T>,
        memory: &mut Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        self.solve_load_with(op, load, start, &Elastic::RIGID, state, memory)
    }

    /// [`Bearing::solve_load`] with elastic inputs `elastic` (memory
    /// [`Bearing::memory_with`]): film, contact, load balance and elastic
    /// deflection solved together ([`crate::elastic`]).
    ///
    /// # Errors
    /// As [`Bearing::solve_load`]; [`Elastic::validate`]'s errors and
    /// [`KernelError::NotConverged`] (`Solver::Elastic`).
    pub fn solve_load_with(
        &self,
        op: &OperatingPoint<T>,
        load: [T; 2],
        start: [T; 2],
        elastic: &Elastic<'_, T>,
        state: &mut FilmState<'_, T>,
        memory: &mut Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        check_load(load)?;
        self.solve_steady(op, start, Some(load), elastic, state, memory)
    }

    fn solve_steady(
        &self,
        op: &OperatingPoint<T>,
        displacement: [T; 2],
        load: Option<[T; 2]>,
        elastic: &Elastic<'_, T>,
        state: &mut FilmState<'_, T>,
        memory: &mut Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        op.validate()?;
        let x = self.border_of(displacement);
        let supplies = self.supplies(op);
        let cold = FilmRequest {
            op,
            supplies: &supplies,
            time: TimeTerm::Steady,
            x,
            load,
            warm: false,
            interpolated: false,
        };
        // A cold start begins on a coarser grid ([`nested`]); should the
        // fine solve fail from there, it is solved cold after all.
        if let Some(start) = self.nested_start(op, x, load, elastic, state, memory)? {
            let request = FilmRequest {
                x: start,
                interpolated: true,
                ..cold
            };
            match self.solve_film(&request, elastic, None, state, memory) {
                Ok(eq) => return Ok(eq),
                Err(e @ KernelError::BufferTooSmall { .. }) => return Err(e),
                Err(_) => {
                    state.pressure.fill(T::zero());
                    state.void_fraction.fill(T::zero());
                }
            }
        }
        self.solve_film(&cold, elastic, None, state, memory)
    }

    /// One film solve (steady or one transient step) of `request` with
    /// elastic inputs `elastic`: one frozen-gap solve for a rigid bore,
    /// the iteration of [`crate::elastic`] for a compliance (a modal one
    /// starting from and updating `modal`, a fresh one when `None`).
    pub(crate) fn solve_film(
        &self,
        request: &FilmRequest<'_, T>,
        elastic: &Elastic<'_, T>,
        modal: Option<&mut ModalState<'_, T>>,
        state: &mut FilmState<'_, T>,
        memory: &mut Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        self.check_state(state)?;
        elastic.validate(self.grid.len())?;
        memory.check(self.memory_with(elastic))?;
        if elastic.compliance.is_rigid() {
            state.deflection.fill(T::zero());
            let mut mem = memory.reborrow();
            let field = elastic_field(elastic, state.deflection, &mut mem)?;
            return self.solve_frozen(request, field, state, mem);
        }
        if self.is_monolithic(request, elastic) {
            return self.solve_modal_coupled(request, elastic, modal, state, memory.reborrow());
        }
        self.solve_partitioned(request, elastic, modal, state, memory.reborrow())
    }

    /// One film solve of `request` at the frozen elastic field `field` (m
    /// per node; `None` for a rigid gap).
    pub(crate) fn solve_frozen(
        &self,
        request: &FilmRequest<'_, T>,
        field: Option<&mut [T]>,
        state: &mut FilmState<'_, T>,
        mut mem: Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        let FilmRequest {
            op,
            load,
            warm,
            interpolated,
            ..
        } = *request;
        let mut setup = self.request_setup(
            request,
            warm || interpolated,
            (&mut *state.gap, &mut *state.asperity_pressure),
            field,
            &mut mem,
        )?;
        let mut fields = FilmFields {
            pressure: &mut *state.pressure,
            void_fraction: &mut *state.void_fraction,
        };
        let balance = match load {
            None if interpolated => CoupledReport::single(self.cavitation.solve_warm(
                &setup.problem(),
                &mut fields,
                mem.reborrow(),
            )?),
            None => CoupledReport::single(self.cavitation.solve(
                &setup.problem(),
                &mut fields,
                mem.reborrow(),
            )?),
            Some(_) => self
                .cavitation
                .solve_coupled(&mut setup, &mut fields, mem.reborrow())?,
        };
        self.equilibrium(op, &setup, &fields, balance)
    }

    /// The solution of a converged film solve of `setup` with fields
    /// `fields` and report `balance`.
    ///
    /// # Errors
    /// [`KernelError::NotFinite`] for a non-finite film integral.
    pub(crate) fn equilibrium(
        &self,
        op: &OperatingPoint<T>,
        setup: &FilmSetup<'_, T, A>,
        fields: &FilmFields<'_, T>,
        balance: CoupledReport<T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        let solution = self.integrate(
            op,
            self.displacement_of(setup.position()),
            &setup.problem(),
            fields.pressure,
            fields.void_fraction,
            setup.asperity_pressure(),
            balance.film,
        );
        if let Some(quantity) = solution.non_finite() {
            return Err(KernelError::NotFinite { quantity });
        }
        Ok(Equilibrium { solution, balance })
    }

    /// The border `x = e/c` of displacement `e` (m).
    pub(crate) fn border_of(&self, e: [T; 2]) -> [T; 2] {
        [e[0] / self.clearance, e[1] / self.clearance]
    }

    /// The displacement `e = x c` (m) of border `x`.
    pub(crate) fn displacement_of(&self, x: [T; 2]) -> [T; 2] {
        [x[0] * self.clearance, x[1] * self.clearance]
    }

    /// The dimensionless supply list for operating point `op`.
    pub fn supplies(&self, op: &OperatingPoint<T>) -> Supplies<T> {
        let p_ref = self.pressure_scale(op);
        let mut out = self.supplies.clone();
        for s in &mut out {
            s.pressure /= p_ref;
        }
        out
    }

    /// The dimensionless supply list of `specs` (SI) for operating point `op`.
    ///
    /// # Errors
    /// As [`Bearing::new`] for a bad supply or too many.
    pub fn supplies_of(
        &self,
        op: &OperatingPoint<T>,
        specs: &[SupplySpec<T>],
    ) -> Result<Supplies<T>, KernelError> {
        let p_ref = self.pressure_scale(op);
        let mut out = Supplies::new();
        for spec in specs {
            let mut region = spec.region(self.radius);
            region.pressure /= p_ref;
            push_supply(&mut out, region)?;
        }
        Ok(out)
    }

    pub(crate) fn check_state(&self, state: &FilmState<'_, T>) -> Result<(), KernelError> {
        let n = self.grid.len();
        check_len("pressure", state.pressure, n)?;
        check_len("void fraction", state.void_fraction, n)?;
        check_len("gap", state.gap, n)?;
        check_len("asperity pressure", state.asperity_pressure, n)?;
        check_len("deflection", state.deflection, n)
    }
}

/// One film solve's request: operating point, supplies (dimensionless),
/// time term, border start `x = e/c`, prescribed load (N; `None`: the
/// position `x` is prescribed) and whether the fields are the last step's
/// converged film (or an interpolated coarser solution).
#[derive(Debug, Clone, Copy)]
pub(crate) struct FilmRequest<'a, T> {
    pub(crate) op: &'a OperatingPoint<T>,
    pub(crate) supplies: &'a [SupplyRegion<T>],
    pub(crate) time: TimeTerm<'a, T>,
    pub(crate) x: [T; 2],
    pub(crate) load: Option<[T; 2]>,
    pub(crate) warm: bool,
    /// The fields are a coarser grid's solution interpolated onto this one
    /// (the nested iteration of a cold steady solve, [`nested`]): solved as
    /// a warm start ([`CavitationModel::solve_warm`]).
    pub(crate) interpolated: bool,
}

/// Memory of a film setup on `n` nodes besides the cavitation model's: face
/// cache, the gap law's slopes, its column table (`3 Nθ ≤ n`), node mask.
pub(crate) const fn setup_memory(n: usize) -> MemReq {
    MemReq::reals((FACE_CACHE_PER_NODE + 2) * n).and(MemReq::flags(n))
}

/// Checks a prescribed load: finite and non-zero.
fn check_load<T: Real>(load: [T; 2]) -> Result<(), KernelError> {
    let w = (load[0] * load[0] + load[1] * load[1]).sqrt();
    if w > T::zero() && w.is_finite() {
        Ok(())
    } else {
        Err(KernelError::InvalidInput {
            field: InputField::Load,
        })
    }
}
