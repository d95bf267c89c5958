//! First-order modal coordinates: every model, damped or not, becomes a set
//! of uncoupled scalar equations `z_k' = λ_k z_k + g_k(t)` with
//! `g = U h + U' h'` piecewise linear, and the physical response
//! `q = Re Σ_k w_k v_k z_k`.
//!
//! - Undamped: from the real mass-normalised modes (`K φ = ω² M φ`), each
//!   mode's coordinate η and its rate combine into one complex coordinate
//!   `z = η + i η'/ω`, which obeys `z' = −iω z + i f/ω` with `f = φᵀ Ke h`;
//!   so λ = −iω, `U = i Φᵀ Ke / ω`, weight 1, and η = Re z.
//! - Damped (any damping matrix): the complex modes of the first-order
//!   form in mass-normalised coordinates `y = Lᵀ q` (M = L Lᵀ), the
//!   velocity scaled by a reference frequency ω_ref so that displacement
//!   and velocity parts weigh alike: `s = (y, y'/ω_ref)`, `s' = A s + …`,
//!   `A W = W Λ`, `z = W⁻¹ s`. A complex pair is kept once with weight 2
//!   (its partner is the conjugate); a real root has weight 1.
//!
//! In both, `U' h'` is what a damper passes from the rail's rate, and a
//! jump Δh of the rail height moves z by `U' Δh` (the impulse rule: the
//! velocity jumps by `M⁻¹ Be Δh`).
//!
//! A basis may also have **rigid coordinates**: the one-sided response's
//! regimes (some wheels off the rail) can leave motions that no spring
//! resists (a whole vehicle in the air). Such a motion p (the zero-frequency
//! modes Φ₀, M-orthonormal) obeys `p'' = Φ₀ᵀ f(t)` exactly, a double
//! integral of a piecewise-linear force; it is propagated as a polynomial,
//! not as a first-order mode (`q = Re Σ w v z + Φ₀ p`). Its motion must not
//! deflect a damper either, which [`ModalBasis::for_equations`] checks.
//! A constant generalised force (the weight a lifted wheel no longer
//! carries) enters the forcing as [`ModalBasis::load`].

use faer::linalg::solvers::{DenseSolveCore, Llt, Solve};
use faer::{Mat, Side, c64};
use railmodal_assembly::System;
use railmodal_modal::{ModalError, ModalQuadratic, Modes, StateEigen, undamped_modes};

use crate::error::DuhamelError;

/// The largest condition number of the damped eigenvector matrix accepted:
/// the modal expansion is then accurate to about κ·ε ≈ 2·10⁻⁸ relative,
/// still well inside what `verify` checks (10⁻⁷ of a channel's peak).
pub const CONDITION_LIMIT: f64 = 1e8;

/// A rigid motion "deflects no damper" when its modal damping is below
/// this fraction of the largest: what is left of a flying wheel's damper
/// after it has been taken out of B is rounding of that size.
const RIGID_DAMPING: f64 = 1e-9;

/// Which route the basis came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BasisKind {
    /// Real mass-normalised modes of an undamped model.
    Undamped,
    /// Complex state-space modes of a damped model.
    Damped,
}

/// Linear equations of motion `M q'' + B q' + K q = Ke h + Be h' + f` with
/// a constant generalised force f: a whole model's (f = 0, from static
/// equilibrium) or one contact regime's.
#[derive(Clone, Debug)]
pub struct Equations {
    /// M (n × n).
    pub mass: Mat<f64>,
    /// B (n × n); exactly zero when nothing is damped.
    pub damping: Mat<f64>,
    /// K (n × n).
    pub stiffness: Mat<f64>,
    /// Ke (n × r).
    pub input_stiffness: Mat<f64>,
    /// Be (n × r).
    pub input_damping: Mat<f64>,
    /// f (n), N or N·m.
    pub load: Vec<f64>,
    /// Whether any damper acts (B ≠ 0).
    pub damped: bool,
}

impl Equations {
    /// The equations of a whole system from its static equilibrium.
    pub fn of(system: &System) -> Self {
        Equations {
            mass: system.mass.clone(),
            damping: system.damping.clone(),
            stiffness: system.stiffness.clone(),
            input_stiffness: system.input_stiffness.clone(),
            input_damping: system.input_damping.clone(),
            load: vec![0.0; system.len()],
            damped: system.is_damped(),
        }
    }
}

/// The modal form of a system's equations of motion.
#[derive(Clone, Debug)]
pub struct ModalBasis {
    /// Which route.
    pub kind: BasisKind,
    /// λ_k, 1/s.
    pub eigenvalues: Vec<c64>,
    /// w_k: 2 for a complex pair kept once, 1 otherwise.
    pub weights: Vec<f64>,
    /// v_k, one column per mode (n × m): `q = Re Σ w_k v_k z_k + Φ₀ p`.
    pub shapes: Mat<c64>,
    /// U (m × r): the rail heights' part of g.
    pub input: Mat<c64>,
    /// U' (m × r): the rail rates' part of g, and the jump of z per unit
    /// jump of a rail height.
    pub input_rate: Mat<c64>,
    /// The constant force's part of g (m).
    pub load: Vec<c64>,
    /// M⁻¹ Ke (n × r): the rail heights' direct part of q''.
    pub mass_input: Mat<f64>,
    /// M⁻¹ Be (n × r): the rail rates' direct part of q''.
    pub mass_input_rate: Mat<f64>,
    /// M⁻¹ f (n): the constant force's direct part of q''.
    pub mass_load: Vec<f64>,
    /// `z = projection · (q; q')` (m × 2n): the modal state of a physical
    /// one.
    pub projection: Mat<c64>,
    /// Φ₀ (n × p): the rigid (zero-frequency) modes, M-orthonormal; p = 0
    /// for a model on its rails.
    pub rigid: Mat<f64>,
    /// Φ₀ᵀ M (p × n): the rigid coordinates of a physical state.
    pub rigid_projection: Mat<f64>,
    /// Φ₀ᵀ Ke (p × r).
    pub rigid_input: Mat<f64>,
    /// Φ₀ᵀ Be (p × r).
    pub rigid_input_rate: Mat<f64>,
    /// Φ₀ᵀ f (p).
    pub rigid_load: Vec<f64>,
    /// κ₂ of the eigenvector matrix in the scaled state (1 for the
    /// undamped route, whose modes are M-orthonormal): the expansion loses
    /// about log₁₀ κ digits.
    pub condition: f64,
    /// The damping is classical (the undamped shapes diagonalise it): the
    /// damped route's roots and eigenvectors are each mode's own, in
    /// closed form (`railmodal_modal::classical_state_eigen`).
    pub classical: bool,
    /// The largest distance of a computed root from the repeated root it
    /// was taken as (0 when none was merged: `railmodal_modal::state_eigen`):
    /// part of [`ModalBasis::phase_accuracy`].
    pub merged_spread: f64,
    /// Per mode, a bound on the error of λ_k, 1/s: undamped, from the
    /// mode's own residual (`railmodal_modal::Modes::eigenvalue_bounds`);
    /// damped, κ·m·ε·|λ|_max (Bauer–Fike). For the coordinates of a
    /// [`ModeBlock`], the block's drift rate instead
    /// ([`ModeBlock::drift_rate`]).
    pub eigenvalue_errors: Vec<f64>,
    /// The nearly defective groups of coordinates kept whole (a critically
    /// damped mode, say): `z' = R z + g` on each block's coordinates.
    /// Empty for nearly every model, whose coordinates are uncoupled.
    pub blocks: Vec<ModeBlock>,
}

/// A nearly defective group of modal coordinates, kept whole in its Schur
/// form (`railmodal_modal::StateBlock`): the coordinates
/// `first .. first + len` obey `z' = R z + g` with R upper triangular, its
/// diagonal their eigenvalues ([`ModalBasis::eigenvalues`]). A defective
/// root (critical damping) has no eigenvector basis, and a nearly
/// defective one only an ill-conditioned one; its Schur vectors are
/// orthonormal, and the block's response `e^{Rs} z₀ + s φ₁(Rs) g₀ +
/// s² φ₂(Rs) g₁` is exact however close its roots are.
#[derive(Clone, Debug)]
pub struct ModeBlock {
    /// The first coordinate.
    pub first: usize,
    /// R (len × len), row-major.
    pub triangular: Vec<c64>,
    /// ‖A Q − Q R‖_F in the scaled state: how far the block's subspace is
    /// from invariant, the backward error of its dynamics.
    pub residual: f64,
    /// κ₂ of R's own unit eigenvectors, infinite for a defective R
    /// ([`railmodal_modal::triangular_eigenvector_condition`]): the growth
    /// of a block whose roots are far apart beside its nilpotent part is
    /// bounded by it ([`railmodal_modal::triangular_growth`]).
    pub eigenvector_condition: f64,
}

impl ModeBlock {
    /// The number of coordinates.
    pub fn len(&self) -> usize {
        (self.triangular.len() as f64).sqrt().round() as usize
    }

    /// Whether it has none (never, for a basis's block).
    pub fn is_empty(&self) -> bool {
        self.triangular.is_empty()
    }

    /// R's entry (i, j).
    pub(crate) fn entry(&self, i: usize, j: usize) -> c64 {
        self.triangular[i * self.len() + j]
    }

    /// The coordinates it holds.
    pub(crate) fn range(&self) -> std::ops::Range<usize> {
        self.first..self.first + self.len()
    }

    /// R x for the block's part x of a coordinate vector.
    pub(crate) fn apply(&self, x: &[c64]) -> Vec<c64> {
        let p = self.len();
        (0..p).map(|i| (i..p).fold(c64::new(0.0, 0.0), |sum, j| sum + self.entry(i, j) * x[j])).collect()
    }

    /// ‖R‖_F: a bound on the rate at which the block's z'' changes
    /// (z''' = R z'').
    pub(crate) fn norm(&self) -> f64 {
        self.triangular.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
    }

    /// R as a matrix.
    fn matrix(&self) -> faer::MatRef<'_, c64> {
        faer::MatRef::from_row_major_slice(&self.triangular, self.len(), self.len())
    }

    /// A bound on `sup_{0 ≤ s ≤ span} ‖e^{Rs}‖₂`
    /// ([`railmodal_modal::triangular_growth`]): the hump a defective
    /// block's coordinates make before they decay.
    pub(crate) fn growth(&self, span: f64) -> f64 {
        railmodal_modal::triangular_growth(self.matrix(), self.eigenvector_condition, span)
    }

    /// The bound on how fast the block's computed exponential drifts from
    /// the exact one, 1/s: a backward error E (‖E‖ ≤ r, the residual) moves
    /// `e^{Rt}` by at most `r t sup‖e^{Rs}‖²` to first order, plus the
    /// rounding of Rs (ε‖R‖). The hump here is Van Loan's alone, never
    /// κ(V_R)'s: that one bounds the coordinates of a block of distinct
    /// roots, but charged here it understated a stiff coupled pair's error
    /// (5.5·10⁻⁹ of the peak against a stated 5.4·10⁻⁹), and a block that
    /// needs it is not formed (`join_ill_conditioned` in
    /// railmodal-modal).
    pub fn drift_rate(&self) -> f64 {
        let hump = railmodal_modal::triangular_growth(self.matrix(), f64::INFINITY, f64::INFINITY);
        (self.residual + f64::EPSILON * self.norm()) * hump * hump
    }

    /// The block's coordinates τ after an anchor:
    /// `e^{Rτ} z₀ + τ φ₁(Rτ) g₀ + τ² φ₂(Rτ) g₁`.
    pub(crate) fn propagate(&self, state: &[c64], forcing: &[c64], slope: &[c64], tau: f64) -> Vec<c64> {
        let p = self.len();
        let [exp, first, second] = crate::phi::block_phi(&self.triangular, p, tau);
        let range = self.range();
        let (z, g, g1) = (&state[range.clone()], &forcing[range.clone()], &slope[range]);
        (0..p)
            .map(|i| {
                (0..p).fold(c64::new(0.0, 0.0), |sum, j| {
                    sum + exp[i * p + j] * z[j] + first[i * p + j] * g[j] + second[i * p + j] * g1[j]
                })
            })
            .collect()
    }
}

impl ModalBasis {
    /// How far, relative to a mode's own size, the closed form's e^{λτ}
    /// can be from the exact response's over a stretch of length `t`
    /// (radians of phase for an undamped mode), largest over the modes.
    /// An error δ in λ puts `e^{λτ}(e^{δτ} − 1) ≈ δτ e^{Re λ τ}` into every
    /// term that has run for τ, so the bound is δ times
    /// `max_{τ ≤ t} τ e^{Re λ τ}`: t for an undamped mode, at most
    /// 1/(e |Re λ|) for a decaying one (a flying damped wheel's relaxing
    /// deflection, λ = −k/b = −6.7·10¹³/s, has forgotten its phase error
    /// long before it could matter). δ is the bound on λ's error
    /// ([`ModalBasis::eigenvalue_errors`]: a posteriori per mode, undamped
    /// from the mode's residual, damped from the quadratic's), plus the
    /// rounding of λτ itself (ε|λ|) and, for a root merged into a repeated
    /// one, [`ModalBasis::merged_spread`]. It grows linearly with t until a
    /// mode's decay takes over ([`ModalBasis::phase_drift`]). To it is
    /// added δ/|λ|, the relative error of the mode's quasi-static terms g/λ
    /// ([`ModalBasis::amplitude_accuracy`]).
    pub fn phase_accuracy(&self, t: f64) -> f64 {
        self.phase_drift(t) + self.amplitude_accuracy()
    }

    /// The phase part of [`ModalBasis::phase_accuracy`]: per mode, the
    /// drift rate of λ times `max_{τ ≤ t} τ e^{Re λ τ}`, largest over the
    /// modes.
    pub fn phase_drift(&self, t: f64) -> f64 {
        self.drift_rates().map(|(lambda, drift)| drift * exposure(lambda.re, t.abs())).fold(0.0, f64::max)
    }

    /// The amplitude part of [`ModalBasis::phase_accuracy`]: the
    /// quasi-static terms g/λ carry λ's relative error δ/|λ|, largest over
    /// the modes. Only a slow real root makes it count: one merged with its
    /// neighbour (−0.008/s beside −1.3·10⁴/s) was known to 4·10⁻⁹ of itself
    /// and put that into the response, while its phase drifted by 10⁻¹⁰.
    /// It is charged once per entry into the basis (a projection of the
    /// state), not per stretch.
    pub fn amplitude_accuracy(&self) -> f64 {
        self.drift_rates().map(|(lambda, drift)| drift / lambda.norm()).fold(0.0, f64::max)
    }

    /// Per mode, λ and the bound on its error's rate of phase drift, 1/s.
    fn drift_rates(&self) -> impl Iterator<Item = (c64, f64)> + '_ {
        self.eigenvalues
            .iter()
            .zip(&self.eigenvalue_errors)
            .map(|(&lambda, error)| (lambda, error + f64::EPSILON * lambda.norm() + self.merged_spread))
    }

    /// The basis of `system`: the undamped route when it has no dampers,
    /// the damped route otherwise. A zero-frequency mode is refused: on its
    /// rails a model with a free motion has no static equilibrium to start
    /// from.
    pub fn new(system: &System) -> Result<Self, DuhamelError> {
        let modes = undamped_modes(system)?;
        let rigid = rigid_count(&modes, &system.stiffness);
        if rigid > 0 {
            let largest = modes.omega_squared.iter().fold(0.0f64, |m, &v| m.max(v));
            return Err(DuhamelError::ZeroFrequency {
                mode: 1,
                omega_squared: modes.omega_squared[0],
                largest,
            });
        }
        Self::from_modes(&Equations::of(system), &modes)
    }

    /// The basis of any linear equations of motion, rigid motions allowed
    /// (they become rigid coordinates). `system` gives the DOFs (only its
    /// size and mass are read besides `equations`).
    pub fn for_equations(system: &System, equations: &Equations) -> Result<Self, DuhamelError> {
        let mut reduced = system.clone();
        reduced.stiffness = equations.stiffness.clone();
        reduced.mass = equations.mass.clone();
        let modes = undamped_modes(&reduced)?;
        Self::from_modes(equations, &modes)
    }

    fn from_modes(equations: &Equations, modes: &Modes) -> Result<Self, DuhamelError> {
        let factor = equations
            .mass
            .llt(Side::Lower)
            .map_err(|_| railmodal_modal::ModalError::MassNotPositiveDefinite)?;
        let rigid = rigid_count(modes, &equations.stiffness);
        let parts = Parts::new(equations, modes, rigid, &factor);
        let basis = if equations.damped { damped(&parts) } else { Ok(undamped(&parts)) };
        // The scalar code of the run follows faer's decompositions.
        railmodal_assembly::clear_upper_vector_state();
        basis
    }

    /// The number of modal coordinates m.
    pub fn len(&self) -> usize {
        self.eigenvalues.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.eigenvalues.is_empty()
    }

    /// The number of DOFs n.
    pub fn dofs(&self) -> usize {
        self.shapes.nrows()
    }

    /// The number of rail inputs r.
    pub fn inputs(&self) -> usize {
        self.mass_input.ncols()
    }

    /// Takes out what only entering the basis reads ([`EntryParts`]: the
    /// projection of a physical state and the inputs' modal forcing),
    /// leaving empty matrices.
    pub(crate) fn take_entry_parts(&mut self) -> EntryParts {
        let take = |matrix: &mut Mat<c64>| std::mem::replace(matrix, Mat::zeros(0, 0));
        let take_real = |matrix: &mut Mat<f64>| std::mem::replace(matrix, Mat::zeros(0, 0));
        EntryParts {
            projection: take(&mut self.projection),
            input: take(&mut self.input),
            input_rate: take(&mut self.input_rate),
            rigid_projection: take_real(&mut self.rigid_projection),
            rigid_input: take_real(&mut self.rigid_input),
            rigid_input_rate: take_real(&mut self.rigid_input_rate),
        }
    }

    /// Puts back what [`ModalBasis::take_entry_parts`] took.
    pub(crate) fn restore_entry_parts(&mut self, parts: EntryParts) {
        self.projection = parts.projection;
        self.input = parts.input;
        self.input_rate = parts.input_rate;
        self.rigid_projection = parts.rigid_projection;
        self.rigid_input = parts.rigid_input;
        self.rigid_input_rate = parts.rigid_input_rate;
    }

    /// The bytes of the whole basis, its entry parts included.
    pub(crate) fn whole_bytes(&self) -> usize {
        let complex = |matrix: &Mat<c64>| 16 * matrix.nrows() * matrix.ncols();
        let real = |matrix: &Mat<f64>| 8 * matrix.nrows() * matrix.ncols();
        self.kept_bytes()
            + complex(&self.projection)
            + complex(&self.input)
            + complex(&self.input_rate)
            + real(&self.rigid_projection)
            + real(&self.rigid_input)
            + real(&self.rigid_input_rate)
    }

    /// The bytes a one-sided record's store of regime bases counts for the
    /// basis: everything but its entry parts (the projection and the
    /// inputs' forcing, which are cached apart).
    pub fn kept_bytes(&self) -> usize {
        let real = |matrix: &Mat<f64>| 8 * matrix.nrows() * matrix.ncols();
        16 * self.shapes.nrows() * self.shapes.ncols()
            + real(&self.mass_input)
            + real(&self.mass_input_rate)
            + real(&self.rigid)
            + 16 * (self.eigenvalues.len() + self.load.len())
            + 8 * (self.weights.len()
                + self.mass_load.len()
                + self.rigid_load.len()
                + self.eigenvalue_errors.len())
            + self.blocks.iter().map(|block| 16 * block.triangular.len()).sum::<usize>()
    }

    /// The index of the block coordinate k belongs to, and its place in it.
    pub(crate) fn block_index(&self, k: usize) -> Option<(usize, usize)> {
        self.blocks.iter().position(|block| block.range().contains(&k)).map(|b| (b, k - self.blocks[b].first))
    }

    /// The block coordinate k belongs to, and its place in it.
    pub(crate) fn block_of(&self, k: usize) -> Option<(&ModeBlock, usize)> {
        self.block_index(k).map(|(b, row)| (&self.blocks[b], row))
    }

    /// `Λ z`, or `R z` on a block's coordinates: the modal dynamics
    /// applied to a coordinate vector (z' = Λ z + g).
    pub(crate) fn dynamics(&self, z: &[c64]) -> Vec<c64> {
        let mut out: Vec<c64> = self.eigenvalues.iter().zip(z).map(|(&lambda, &z)| lambda * z).collect();
        for block in &self.blocks {
            let range = block.range();
            out[range.clone()].copy_from_slice(&block.apply(&z[range]));
        }
        out
    }

    /// The number of rigid coordinates p.
    pub fn rigid_len(&self) -> usize {
        self.rigid.ncols()
    }

    /// The modal state of the vehicle at rest in static equilibrium on the
    /// rail heights `h`: `z = −Λ⁻¹ U h` (the fixed point of
    /// `z' = Λ z + U h`, which is `q = K⁻¹ Ke h`, `q' = 0`).
    pub fn rest(&self, heights: &[f64]) -> Vec<c64> {
        let mut rest: Vec<c64> =
            (0..self.len()).map(|k| -self.project(&self.input, k, heights) / self.eigenvalues[k]).collect();
        // A block's fixed point solves R z = −U h: back substitution.
        for block in &self.blocks {
            let p = block.len();
            for i in (0..p).rev() {
                let k = block.first + i;
                let coupled = (i + 1..p)
                    .fold(c64::new(0.0, 0.0), |sum, j| sum + block.entry(i, j) * rest[block.first + j]);
                rest[k] = (-self.project(&self.input, k, heights) - coupled) / block.entry(i, i);
            }
        }
        rest
    }

    /// Row k of `matrix` (m × r) times the real vector `values`.
    pub(crate) fn project(&self, matrix: &Mat<c64>, k: usize, values: &[f64]) -> c64 {
        values.iter().enumerate().fold(c64::new(0.0, 0.0), |sum, (r, &value)| sum + matrix[(k, r)] * value)
    }

    /// The modal and rigid state `(z, p, p')` of a physical state (q, q').
    pub(crate) fn coordinates(&self, q: &[f64], velocity: &[f64]) -> (Vec<c64>, Vec<f64>, Vec<f64>) {
        let n = self.dofs();
        let modal = (0..self.len())
            .map(|k| {
                (0..n).fold(c64::new(0.0, 0.0), |sum, i| {
                    sum + self.projection[(k, i)] * q[i] + self.projection[(k, n + i)] * velocity[i]
                })
            })
            .collect();
        let rigid = |values: &[f64]| -> Vec<f64> {
            (0..self.rigid_len())
                .map(|j| (0..n).map(|i| self.rigid_projection[(j, i)] * values[i]).sum())
                .collect()
        };
        (modal, rigid(q), rigid(velocity))
    }

    /// The physical state (q, q') of a modal and rigid state.
    pub(crate) fn physical(&self, modal: &[c64], rigid: &[f64], rigid_rate: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = self.dofs();
        let mut q = vec![0.0; n];
        let mut velocity = vec![0.0; n];
        let rates = if self.blocks.is_empty() { Vec::new() } else { self.dynamics(modal) };
        for i in 0..n {
            for k in 0..self.len() {
                let term = self.shapes[(i, k)] * modal[k] * self.weights[k];
                q[i] += term.re;
                velocity[i] += if rates.is_empty() {
                    (term * self.eigenvalues[k]).re
                } else {
                    (self.shapes[(i, k)] * rates[k] * self.weights[k]).re
                };
            }
            for j in 0..self.rigid_len() {
                q[i] += self.rigid[(i, j)] * rigid[j];
                velocity[i] += self.rigid[(i, j)] * rigid_rate[j];
            }
        }
        (q, velocity)
    }
}

/// What a basis needs only while a trajectory enters it and carries a
/// state across its breakpoints (the projection `z = P (q; q')` and the
/// inputs' forcing U, U′ and their rigid parts), not to evaluate one:
/// about half of a basis of n DOFs on r ≈ n rail links (16·m·(2n + 2r)
/// bytes of complex numbers). A one-sided run keeps it only for the
/// regimes it may re-enter soon, in a bounded cache ([`crate::contact`]).
#[derive(Clone, Debug)]
pub(crate) struct EntryParts {
    projection: Mat<c64>,
    input: Mat<c64>,
    input_rate: Mat<c64>,
    rigid_projection: Mat<f64>,
    rigid_input: Mat<f64>,
    rigid_input_rate: Mat<f64>,
}

impl EntryParts {
    /// The bytes it holds.
    pub(crate) fn bytes(&self) -> usize {
        let complex = |matrix: &Mat<c64>| 16 * matrix.nrows() * matrix.ncols();
        let real = |matrix: &Mat<f64>| 8 * matrix.nrows() * matrix.ncols();
        complex(&self.projection)
            + complex(&self.input)
            + complex(&self.input_rate)
            + real(&self.rigid_projection)
            + real(&self.rigid_input)
            + real(&self.rigid_input_rate)
    }
}

/// `max_{0 ≤ τ ≤ t} τ e^{rate·τ}` for a mode of decay rate `rate` (Re λ):
/// how long an error in λ has to act on a term that has not yet decayed.
fn exposure(rate: f64, t: f64) -> f64 {
    // The maximum is at the end unless the term decays past τ = 1/|rate|
    // first (a rate a rounding above zero grows, and is charged for it).
    if -rate * t <= 1.0 { t * (rate * t).exp() } else { 1.0 / (std::f64::consts::E * -rate) }
}

/// How many of the lowest modes have zero frequency.
fn rigid_count(modes: &Modes, stiffness: &Mat<f64>) -> usize {
    let n = modes.len();
    let largest = modes.omega_squared.iter().fold(0.0f64, |m, &v| m.max(v));
    // ω² at rounding level of the largest is a zero frequency, unless the
    // mode's own strain energy says otherwise: φᵀKφ is a sum of terms
    // K_ij φ_i φ_j, and a free motion's sum cancels to rounding of those
    // terms, while a soft mode of a graded system (a body on 10³ N/m above
    // a wheel on a 10¹⁵ N/m contact, ω² = 2.5 under a floor of 11) keeps
    // its energy whole. Regression: `respond` refused such a model as
    // having a zero frequency, though `modes` gave ω² = 2.5.
    let floor = railmodal_assembly::eigen_noise_floor(n, largest);
    let free = |k: usize| {
        let (mut energy, mut terms) = (0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                let term = stiffness[(i, j)] * modes.shapes[(i, k)] * modes.shapes[(j, k)];
                energy += term;
                terms += term.abs();
            }
        }
        energy <= railmodal_assembly::eigen_noise_floor(n, terms)
    };
    // The modes ascend: the rigid ones are the lowest.
    (0..n).take_while(|&k| modes.omega_squared[k] <= floor && free(k)).count()
}

/// What both routes start from: the undamped modes split into rigid and
/// elastic ones, and the products every route needs.
struct Parts<'a> {
    equations: &'a Equations,
    modes: &'a Modes,
    /// The number of rigid modes (the lowest p).
    rigid: usize,
    /// Φ_e (n × n_e), the elastic modes.
    elastic: Mat<f64>,
    /// M Φ (n × n).
    mass_shapes: Mat<f64>,
    mass_input: Mat<f64>,
    mass_input_rate: Mat<f64>,
    mass_load: Vec<f64>,
}

impl<'a> Parts<'a> {
    fn new(equations: &'a Equations, modes: &'a Modes, rigid: usize, factor: &Llt<f64>) -> Self {
        let n = modes.len();
        let load = Mat::from_fn(n, 1, |i, _| equations.load[i]);
        let mass_load = factor.solve(&load);
        Parts {
            equations,
            modes,
            rigid,
            elastic: modes.shapes.subcols(rigid, n - rigid).to_owned(),
            mass_shapes: &equations.mass * &modes.shapes,
            mass_input: factor.solve(&equations.input_stiffness),
            mass_input_rate: factor.solve(&equations.input_damping),
            mass_load: (0..n).map(|i| mass_load[(i, 0)]).collect(),
        }
    }

    fn n(&self) -> usize {
        self.modes.len()
    }

    /// Φ_eᵀ X for X (n × r).
    fn elastic_times(&self, matrix: &Mat<f64>) -> Mat<f64> {
        self.elastic.transpose() * matrix
    }

    fn elastic_load(&self) -> Vec<f64> {
        let n = self.n();
        (0..n - self.rigid)
            .map(|k| (0..n).map(|i| self.elastic[(i, k)] * self.equations.load[i]).sum())
            .collect()
    }

    /// The rigid part of a basis: Φ₀ and its projections.
    fn fill_rigid(&self, basis: &mut ModalBasis) {
        let (n, p) = (self.n(), self.rigid);
        let shapes = self.modes.shapes.subcols(0, p).to_owned();
        basis.rigid_projection = Mat::from_fn(p, n, |j, i| self.mass_shapes[(i, j)]);
        basis.rigid_input = shapes.transpose() * &self.equations.input_stiffness;
        basis.rigid_input_rate = shapes.transpose() * &self.equations.input_damping;
        basis.rigid_load =
            (0..p).map(|j| (0..n).map(|i| shapes[(i, j)] * self.equations.load[i]).sum()).collect();
        basis.rigid = shapes;
    }

    /// A basis with the given elastic part and the shared pieces.
    #[allow(clippy::too_many_arguments)]
    fn basis(
        &self,
        kind: BasisKind,
        eigenvalues: Vec<c64>,
        weights: Vec<f64>,
        shapes: Mat<c64>,
        input: Mat<c64>,
        input_rate: Mat<c64>,
        load: Vec<c64>,
        projection: Mat<c64>,
        condition: f64,
    ) -> ModalBasis {
        let mut basis = ModalBasis {
            kind,
            eigenvalues,
            weights,
            shapes,
            input,
            input_rate,
            load,
            mass_input: self.mass_input.clone(),
            mass_input_rate: self.mass_input_rate.clone(),
            mass_load: self.mass_load.clone(),
            projection,
            rigid: Mat::zeros(0, 0),
            rigid_projection: Mat::zeros(0, 0),
            rigid_input: Mat::zeros(0, 0),
            rigid_input_rate: Mat::zeros(0, 0),
            rigid_load: Vec::new(),
            condition,
            classical: false,
            merged_spread: 0.0,
            eigenvalue_errors: Vec::new(),
            blocks: Vec::new(),
        };
        self.fill_rigid(&mut basis);
        basis
    }
}

fn undamped(parts: &Parts<'_>) -> ModalBasis {
    let (n, p) = (parts.n(), parts.rigid);
    let r = parts.equations.input_stiffness.ncols();
    let omega = &parts.modes.omega[p..];
    let elastic = n - p;
    let modal_input = parts.elastic_times(&parts.equations.input_stiffness); // Φᵀ Ke
    let modal_rate = parts.elastic_times(&parts.equations.input_damping); // Φᵀ Be (0 here)
    let scaled =
        |matrix: &Mat<f64>| Mat::from_fn(elastic, r, |k, j| c64::new(0.0, matrix[(k, j)] / omega[k]));
    let load = parts.elastic_load();
    // z = η + i η'/ω with η = Φᵀ M q.
    let projection = Mat::from_fn(elastic, 2 * n, |k, i| {
        if i < n {
            c64::new(parts.mass_shapes[(i, p + k)], 0.0)
        } else {
            c64::new(0.0, parts.mass_shapes[(i - n, p + k)] / omega[k])
        }
    });
    let bounds = parts.modes.eigenvalue_bounds(&parts.equations.stiffness, &parts.equations.mass);
    // |√a − √b| = |a − b| / (√a + √b): ω's error from ω²'s, either side.
    let errors = omega
        .iter()
        .zip(&bounds[p..])
        .map(|(&omega, &bound)| bound / (omega + (omega * omega - bound).max(0.0).sqrt()))
        .collect();
    let mut basis = parts.basis(
        BasisKind::Undamped,
        omega.iter().map(|&omega| c64::new(0.0, -omega)).collect(),
        vec![1.0; elastic],
        Mat::from_fn(n, elastic, |i, k| c64::new(parts.elastic[(i, k)], 0.0)),
        scaled(&modal_input),
        scaled(&modal_rate),
        load.iter().zip(omega).map(|(&f, &omega)| c64::new(0.0, f / omega)).collect(),
        projection,
        1.0,
    );
    basis.eigenvalue_errors = errors;
    basis
}

/// The damped route in the undamped modal coordinates η = Φᵀ M q, where
/// `η'' + C η' + Ω² η = Φᵀ f` with `C = Φᵀ B Φ`: the rigid rows of C must
/// vanish (a rigid motion deflects no damper), and the elastic part is the
/// first-order problem `s = (η_e, η_e'/ω_ref)`, `s' = A s + (0; Φ_eᵀ f/ω_ref)`,
/// `A W = W Λ`, `z = W⁻¹ s`.
fn damped(parts: &Parts<'_>) -> Result<ModalBasis, DuhamelError> {
    let (n, p) = (parts.n(), parts.rigid);
    let ne = n - p;
    let r = parts.equations.input_stiffness.ncols();
    let modal_damping = parts.modes.shapes.transpose() * &parts.equations.damping * &parts.modes.shapes;
    let largest = (0..n).map(|i| modal_damping[(i, i)].abs()).fold(0.0, f64::max);
    for j in 0..p {
        let worst = (0..n).map(|i| modal_damping[(j, i)].abs()).fold(0.0, f64::max);
        if worst > RIGID_DAMPING * largest {
            return Err(DuhamelError::DampedRigidMotion { mode: j + 1, damping: worst, largest });
        }
    }
    if ne == 0 {
        // Nothing elastic: a free body whose dampers all fly.
        return Ok(parts.basis(
            BasisKind::Damped,
            Vec::new(),
            Vec::new(),
            Mat::zeros(n, 0),
            Mat::zeros(0, r),
            Mat::zeros(0, r),
            Vec::new(),
            Mat::zeros(0, 2 * n),
            1.0,
        ));
    }
    // The one damped route (railmodal_modal::ModalQuadratic): classical
    // damping in closed form per mode (no eigen solver to cluster close roots
    // of different modes: B = K crowds every slow root near −1), any other
    // through checked eigenvectors; every root refined and bounded.
    let quadratic = ModalQuadratic::new(
        parts.modes,
        &parts.equations.stiffness,
        &parts.equations.mass,
        &parts.equations.damping,
        p,
    );
    let reference = quadratic.reference();
    let classical = quadratic.classical().is_some();
    let eigen = quadratic.eigen().map_err(defective)?;
    let StateEigen { kept, columns, kept_columns, merged_spread, mut errors, blocks, .. } = eigen;
    let blocks: Vec<ModeBlock> = blocks
        .into_iter()
        .map(|block| {
            let p = block.len();
            ModeBlock {
                first: block.first,
                triangular: (0..p * p).map(|e| block.triangular[(e / p, e % p)]).collect(),
                residual: block.residual,
                eigenvector_condition: block.eigenvector_condition,
            }
        })
        .collect();
    // A block's coordinates drift by the block's exponential's bound, not
    // by its roots' (a defective root is known only to about r^{1/p}, but
    // e^{Rt} to about r·t).
    for block in &blocks {
        let drift = block.drift_rate();
        errors[block.range()].iter_mut().for_each(|error| *error = drift);
    }
    let full = Mat::from_fn(2 * ne, 2 * ne, |i, j| columns[j][i]);
    let singular = full
        .singular_values()
        .map_err(|_| DuhamelError::NoConvergence { what: "singular values of the eigenvector matrix" })?;
    let condition = singular[0] / singular[2 * ne - 1];
    if condition.is_nan() || condition > CONDITION_LIMIT {
        return Err(DuhamelError::Defective {
            condition,
            limit: CONDITION_LIMIT,
            digits: condition.log10(),
            detail: closest_pair(&kept),
        });
    }
    let inverse = full.partial_piv_lu().inverse();
    let m = kept.len();
    // g = W⁻¹ (0; Φ_eᵀ X / ω_ref) for the inputs X.
    let forcing = |modal: &Mat<f64>| {
        Mat::from_fn(m, modal.ncols(), |k, j| {
            let row = kept_columns[k];
            (0..ne)
                .fold(c64::new(0.0, 0.0), |sum, i| sum + inverse[(row, ne + i)] * (modal[(i, j)] / reference))
        })
    };
    let load = parts.elastic_load();
    let load_matrix = Mat::from_fn(ne, 1, |i, _| load[i]);
    let modal_load = forcing(&load_matrix);
    // q = Φ_e η_e, η_e = the top half of s.
    let shapes = Mat::from_fn(n, m, |i, k| {
        let column = &columns[kept_columns[k]];
        (0..ne).fold(c64::new(0.0, 0.0), |sum, e| sum + column[e] * parts.elastic[(i, e)])
    });
    // z = W⁻¹ (Φ_eᵀ M q; Φ_eᵀ M q' / ω_ref).
    let projection = Mat::from_fn(m, 2 * n, |k, i| {
        let row = kept_columns[k];
        if i < n {
            (0..ne).fold(c64::new(0.0, 0.0), |sum, e| sum + inverse[(row, e)] * parts.mass_shapes[(i, p + e)])
        } else {
            (0..ne).fold(c64::new(0.0, 0.0), |sum, e| {
                sum + inverse[(row, ne + e)] * (parts.mass_shapes[(i - n, p + e)] / reference)
            })
        }
    });
    let mut basis = parts.basis(
        BasisKind::Damped,
        kept.iter().map(|&(lambda, _)| lambda).collect(),
        kept.iter().map(|&(_, weight)| weight).collect(),
        shapes,
        forcing(&parts.elastic_times(&parts.equations.input_stiffness)),
        forcing(&parts.elastic_times(&parts.equations.input_damping)),
        (0..m).map(|k| modal_load[(k, 0)]).collect(),
        projection,
        condition,
    );
    basis.classical = classical;
    basis.merged_spread = merged_spread;
    basis.eigenvalue_errors = errors;
    basis.blocks = blocks;
    Ok(basis)
}

/// A defective root as the closed form refuses it.
fn defective(error: ModalError) -> DuhamelError {
    match error {
        ModalError::DefectiveEigenvalue { eigenvalue, multiplicity, residual } => DuhamelError::Defective {
            condition: f64::INFINITY,
            limit: CONDITION_LIMIT,
            digits: 16.0,
            detail: format!(
                "; λ = {:.6e}{:+.6e}i, {multiplicity} times a root, has fewer independent eigenvectors \
                 (residual {residual:.1e} of ‖A‖)",
                eigenvalue.re, eigenvalue.im
            ),
        },
        other => DuhamelError::Modal(other),
    }
}

/// The two kept eigenvalues closest to each other, for the error message.
fn closest_pair(kept: &[(c64, f64)]) -> String {
    // Every eigenvalue of the state matrix: a pair's partner is its conjugate.
    let all: Vec<c64> = kept
        .iter()
        .flat_map(|&(lambda, weight)| if weight == 2.0 { vec![lambda, lambda.conj()] } else { vec![lambda] })
        .collect();
    let mut best: Option<(f64, c64, c64)> = None;
    for (i, &a) in all.iter().enumerate() {
        for &b in &all[i + 1..] {
            let distance = (a - b).norm() / a.norm().max(b.norm());
            if best.is_none_or(|(d, _, _)| distance < d) {
                best = Some((distance, a, b));
            }
        }
    }
    match best {
        Some((_, a, b)) => format!(
            "; closest eigenvalues λ = {:.6e}{:+.6e}i and {:.6e}{:+.6e}i (damping ratios {:.6}, {:.6})",
            a.re,
            a.im,
            b.re,
            b.im,
            -a.re / a.norm(),
            -b.re / b.norm()
        ),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::exposure;

    /// `max_{τ ≤ t} τ e^{rate·τ}`, written out: t for an undamped mode,
    /// the end value while the decay is slower than the record, 1/(e|rate|)
    /// once it is faster, and a rounding-positive rate charged its growth.
    #[test]
    fn the_exposure_is_the_largest_time_an_error_acts_on_a_live_term() {
        assert_eq!(exposure(0.0, 30.0), 30.0);
        let slow = exposure(-0.05, 10.0);
        assert!((slow - 10.0 * (-0.5f64).exp()).abs() <= 1e-15 * slow, "{slow}");
        let fast = exposure(-6.7e13, 3.0);
        assert!((fast - 1.0 / (std::f64::consts::E * 6.7e13)).abs() <= 1e-15 * fast, "{fast}");
        // Continuous where the two forms meet, at τ = 1/|rate|.
        let meet = exposure(-2.0, 0.5);
        assert!((meet - 0.5 / std::f64::consts::E).abs() <= 1e-16, "{meet}");
        assert!(exposure(1e-3, 100.0) > 100.0, "a growing term is charged its growth");
    }
}
