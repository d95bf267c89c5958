//! Damped modes of `M q'' + B q' + K q = 0` for any damping matrix, through
//! the first-order form `x' = A x`, `x = (q, q')`,
//! `A = [[0, I], [−M⁻¹K, −M⁻¹B]]`, whose eigenvalues are the roots λ of
//! `det(M λ² + B λ + K) = 0`.

use faer::{Mat, MatRef, Par, c64};
use railmodal_assembly::System;

use crate::error::ModalError;
use crate::quadratic::ModalQuadratic;

/// One damped mode: a complex-conjugate pair (reported once, Im λ > 0) or
/// a real root (overdamped, or a rigid-body motion).
#[derive(Clone, Debug, PartialEq)]
pub struct DampedMode {
    /// The eigenvalue λ (1/s).
    pub eigenvalue: c64,
    /// Whether λ is real: an overdamped motion, not an oscillation.
    pub real: bool,
    /// Undamped natural frequency |λ|, rad/s.
    pub natural_omega: f64,
    /// Damped frequency Im λ, rad/s (0 for a real root).
    pub damped_omega: f64,
    /// Damping ratio −Re λ / |λ| (1 for a real negative root).
    pub damping_ratio: f64,
    /// The DOF part of the eigenvector, scaled so that its largest-magnitude
    /// component is 1 (real, positive).
    pub shape: Vec<c64>,
    /// An a posteriori bound on the error of λ, 1/s ([`ModalQuadratic`];
    /// for a nearly defective root, [`StateBlock::root_error`]).
    pub eigenvalue_error: f64,
    /// Whether λ belongs to a nearly defective group ([`StateBlock`]: a
    /// critically damped mode, say), whose roots have no separate
    /// eigenvectors: the shape is then a Schur vector of the group.
    pub nearly_defective: bool,
}

/// Imaginary parts below this fraction of |λ| are rounding: the root is
/// real. The one rule for `modes` and the closed form.
pub const REAL_TOLERANCE: f64 = 1e-10;

/// The damped modes, ascending by natural frequency |λ|, through the one
/// damped route ([`ModalQuadratic`]): the undamped modal coordinates, each
/// root refined on the quadratic and bounded
/// ([`DampedMode::eigenvalue_error`]). Where the damping is classical (the
/// undamped shapes diagonalise it: proportional or Rayleigh damping), each
/// mode's roots come in closed form from its ω and modal damping, with the
/// undamped shape.
pub fn damped_modes(system: &System) -> Result<Vec<DampedMode>, ModalError> {
    let modes = crate::undamped_modes(system)?;
    let n = modes.len();
    let quadratic = ModalQuadratic::new(&modes, &system.stiffness, &system.mass, &system.damping, 0);
    let eigen = quadratic.eigen()?;
    let mut damped = Vec::with_capacity(eigen.kept.len());
    for (slot, (&(lambda, weight), &column)) in eigen.kept.iter().zip(&eigen.kept_columns).enumerate() {
        let real = weight == 1.0;
        let magnitude = lambda.norm();
        // q = Φ u, u the modal part of the state vector.
        let modal = &eigen.columns[column][..n];
        let mut shape: Vec<c64> = (0..n)
            .map(|i| (0..n).fold(c64::new(0.0, 0.0), |sum, k| sum + modal[k] * modes.shapes[(i, k)]))
            .collect();
        let peak_index = (0..n)
            .fold(0, |best, i| if shape[i].norm() > shape[best].norm() * (1.0 + 1e-9) { i } else { best });
        let peak = shape[peak_index];
        if peak.norm() > 0.0 {
            shape.iter_mut().for_each(|z| *z /= peak);
        }
        damped.push(DampedMode {
            eigenvalue: lambda,
            real,
            natural_omega: magnitude,
            damped_omega: if real { 0.0 } else { lambda.im },
            damping_ratio: if magnitude > 0.0 { -lambda.re / magnitude } else { 0.0 },
            shape,
            eigenvalue_error: eigen.errors[slot],
            nearly_defective: eigen.block_of(slot).is_some(),
        });
    }
    damped.sort_by(|a, b| {
        a.natural_omega.total_cmp(&b.natural_omega).then(a.eigenvalue.re.total_cmp(&b.eigenvalue.re))
    });
    Ok(damped)
}

/// Roots closer than this fraction of the largest |λ| are examined
/// together: they may share an eigenspace (a repeated root, which faer
/// separates by about 10⁻¹³ relative) or be distinct but close (the slow
/// roots of an overdamped plate, 10⁻⁷ apart).
const NEAR: f64 = 1e-6;

/// Close roots keep their own eigenvalues and eigenvectors when those
/// vectors are this well conditioned as a set (κ₂ of the unit columns):
/// they are then distinct eigenvectors, and merging the roots would put an
/// error of their spread times t into every phase. Above it the vectors
/// are not determined one by one (a repeated root's eigenspace), and the
/// group's eigenspace is taken whole at the mean root.
const DISTINCT_CONDITION: f64 = 1e4;

/// A computed eigenpair is accepted when `‖A w − λ w‖ ≤ RESIDUAL·‖A‖_F` for
/// unit w (a backward-stable solve gives about n·ε).
const RESIDUAL: f64 = 1e-10;

/// A lone root's eigenvector from faer's decomposition is kept when its
/// residual is within this many n·ε‖A‖: it is then an exact eigenvector of
/// a matrix as close to A as a backward-stable solve's (the SVD's null
/// vector's included), and it costs nothing more (an SVD per root was a
/// quarter of a one-sided damped study's time).
const LONE_RESIDUAL: f64 = 4.0;

/// The eigen decomposition of a real matrix as the damped routes use it.
#[derive(Clone, Debug, PartialEq)]
pub struct StateEigen {
    /// The kept eigenvalues (Im λ ≥ 0; a real root's rounding dropped) and
    /// their weights: 2 for a complex pair kept once, 1 for a real root.
    pub kept: Vec<(c64, f64)>,
    /// Every eigenvector, unit length: a pair's partner is the exact
    /// conjugate, a real root's vector is real.
    pub columns: Vec<Vec<c64>>,
    /// Where each kept eigenvalue's column is.
    pub kept_columns: Vec<usize>,
    /// The largest distance of a computed root from the mean it was merged
    /// into (0 when no roots were merged): every phase e^{λt} of a merged
    /// root may be off by this times t.
    pub merged_spread: f64,
    /// Per kept root: whether it is a merged repeated root (its eigenspace
    /// taken whole at the group's mean).
    pub merged: Vec<bool>,
    /// Per kept root: whether it is one of a group of close roots separated
    /// by Rayleigh–Ritz on their invariant subspace (its vector is not
    /// refined alone: inverse iteration would pull the group's vectors
    /// together).
    pub clustered: Vec<bool>,
    /// Per kept root: an a posteriori bound on |λ − λ*|, 1/s, filled by
    /// [`crate::ModalQuadratic::eigen`] (empty from the bare solvers).
    pub errors: Vec<f64>,
    /// The nearly defective groups, kept whole as blocks of their Schur
    /// form (empty where every root has its own eigenvector).
    pub blocks: Vec<StateBlock>,
}

/// A group of roots whose eigenvectors are not determined one by one (a
/// defective or nearly defective root: critical damping, the exceptional
/// point where a complex pair becomes two real roots), kept whole: its
/// columns are orthonormal Schur vectors Q of its invariant subspace, and
/// the group's coordinates obey `z' = R z + g` with R upper triangular
/// (`A Q = Q R` to [`StateBlock::residual`]). R's diagonal is the group's
/// roots, in the order of the kept roots `first .. first + len`.
///
/// A real group's Schur vectors are complex; its coordinates then are too,
/// but the physical motion `Q z` they make is real (the subspace is), so
/// such a root keeps weight 1.
#[derive(Clone, Debug, PartialEq)]
pub struct StateBlock {
    /// The first of the group's kept roots.
    pub first: usize,
    /// R (len × len), upper triangular.
    pub triangular: Mat<c64>,
    /// ‖A Q − Q R‖_F: Q is an exact invariant subspace of a matrix this
    /// close to A, and R the exact restriction of that matrix to it.
    pub residual: f64,
    /// κ₂ of R's own unit eigenvectors, infinite for a defective R
    /// ([`crate::triangular_eigenvector_condition`]).
    pub eigenvector_condition: f64,
}

impl StateEigen {
    /// The block a kept root belongs to, if any.
    pub fn block_of(&self, slot: usize) -> Option<&StateBlock> {
        self.blocks.iter().find(|block| (block.first..block.first + block.len()).contains(&slot))
    }
}

impl StateBlock {
    /// The block of R's group whose first kept root is `first`.
    pub fn new(first: usize, triangular: Mat<c64>, residual: f64) -> Self {
        let eigenvector_condition = crate::triangular_eigenvector_condition(triangular.as_ref());
        Self { first, triangular, residual, eigenvector_condition }
    }

    /// The number of roots in the group.
    pub fn len(&self) -> usize {
        self.triangular.nrows()
    }

    /// Whether it has none (never, for a block of a decomposition).
    pub fn is_empty(&self) -> bool {
        self.triangular.nrows() == 0
    }

    /// ‖N‖_F, N the strictly upper part of R: how far the group is from
    /// having its own eigenvectors (0 for a diagonalisable R).
    pub fn nilpotent_norm(&self) -> f64 {
        let size = self.len();
        (0..size)
            .flat_map(|i| (i + 1..size).map(move |j| (i, j)))
            .map(|(i, j)| self.triangular[(i, j)].norm_sqr())
            .sum::<f64>()
            .sqrt()
    }

    /// A bound on the distance of each exact root of the group from R's
    /// diagonal: Henrici's theorem with the backward error r,
    /// `max(θ, θ^{1/p})`, `θ = r Σ_{k<p} ‖N‖^k`. A defective root is
    /// determined only to about r^{1/p}; the block's response is not
    /// affected by that (it is the exponential of R, which r perturbs by
    /// about r, not r^{1/p}).
    ///
    /// (Bauer–Fike's `κ(V_R) r` is no bound here: it bounds R's roots
    /// against those of R + E, not against A's when the block is close to
    /// other roots. A block of a repeated root, κ(V_R) = 1, stated 9.5·10⁻¹²
    /// for roots 2.7·10⁻⁷ off: its twin 1.35/s away was outside it.)
    pub fn root_error(&self) -> f64 {
        let nilpotent = self.nilpotent_norm();
        let theta = self.residual * (0..self.len()).map(|k| nilpotent.powi(k as i32)).sum::<f64>();
        theta.max(theta.powf(1.0 / self.len() as f64))
    }
}

/// The eigenvalues and checked eigenvectors of a real (state) matrix: a pair's
/// partner as the exact conjugate, a real root's vector real, unit length.
///
/// faer's eigenvalues are used, and its eigenvectors only for a lone root
/// whose residual is a backward-stable solve's ([`LONE_RESIDUAL`]): for a
/// repeated complex pair (the wagon's two identical bogies pitching, in
/// every load variant) its back-substitution can return a vector that is
/// not an eigenvector at all (residual 0.3 ‖A‖ on the damped wagon).
/// Otherwise each eigenvector is the null vector of `A − λ I` from an SVD
/// (its smallest singular vector). Roots within 10⁻⁶ of the largest |λ| of
/// each other are examined as a group, judged by Rayleigh–Ritz on its invariant subspace: a `T` scalar
/// to rounding is one repeated root, its eigenspace orthonormal; a `T`
/// with well-conditioned eigenvectors (κ₂ ≤ 10⁴) gives distinct roots,
/// exactly, however close ([`StateEigen::clustered`]). Otherwise the
/// roots' own null vectors where those are well conditioned as a set, and
/// a nearly defective group is kept whole as a Schur block
/// ([`StateBlock`]). A second pass joins into blocks the roots whose
/// vectors, each in its own scale, are nearly dependent as a set, however
/// far apart the roots are (`join_ill_conditioned`). Every pair is checked
/// by its residual and every block by its invariance; what cannot be made
/// to pass (a cluster beyond 12 roots) is refused.
pub(crate) fn state_eigen(state: &Mat<f64>, reference: f64) -> Result<StateEigen, ModalError> {
    let size = state.nrows();
    let eigen = state.eigen().map_err(|_| ModalError::NoConvergence { what: "state matrix" })?;
    let values: Vec<c64> = (0..size).map(|i| eigen.S()[i]).collect();
    let scale = values.iter().map(|v| v.norm()).fold(1.0, f64::max);
    let norm = state.norm_l2();
    // The roots with Im ≥ 0 (a real root has its imaginary rounding
    // dropped), each with whether it belongs to a real group and how many
    // roots it stands for: a complex root so close to its own conjugate
    // that their vectors' condition passes DISTINCT_CONDITION (about
    // |λ|/Im λ) stands for both, in a real group (a nearly defective real
    // double root that rounding split into a pair, or a pair within 10⁻⁸
    // of critical damping: only the pair's invariant subspace is
    // determined).
    let (upper, origin): (Vec<(c64, bool, usize)>, Vec<usize>) = values
        .iter()
        .enumerate()
        .filter_map(|(index, &lambda)| {
            if lambda.im.abs() <= REAL_TOLERANCE * lambda.norm() {
                Some(((c64::new(lambda.re, 0.0), true, 1), index))
            } else if lambda.im > 0.0 && lambda.im * DISTINCT_CONDITION <= lambda.norm() {
                Some(((lambda, true, 2), index))
            } else {
                (lambda.im > 0.0).then_some(((lambda, false, 1), index))
            }
        })
        .unzip();
    let mut assigned = vec![false; upper.len()];
    let mut decomposition = StateEigen {
        kept: Vec::new(),
        columns: Vec::new(),
        kept_columns: Vec::new(),
        merged_spread: 0.0,
        merged: Vec::new(),
        clustered: Vec::new(),
        errors: Vec::new(),
        blocks: Vec::new(),
    };
    let mut units = Vec::new();
    for first in 0..upper.len() {
        if assigned[first] {
            continue;
        }
        let real = upper[first].1;
        // The group: every unassigned root of the same kind within NEAR of
        // one already in it.
        let mut members = vec![first];
        assigned[first] = true;
        let mut grown = true;
        while grown {
            grown = false;
            for other in first + 1..upper.len() {
                if !assigned[other]
                    && upper[other].1 == real
                    && members.iter().any(|&m| (upper[other].0 - upper[m].0).norm() <= NEAR * scale)
                {
                    members.push(other);
                    assigned[other] = true;
                    grown = true;
                }
            }
        }
        // The group's dimension, and its mean root (a straddling pair's
        // two roots average to its real part).
        let count: usize = members.iter().map(|&m| upper[m].2).sum();
        let straddling = members.iter().any(|&m| upper[m].2 == 2);
        let mean = members.iter().fold(c64::new(0.0, 0.0), |sum, &m| {
            let (lambda, _, roots) = upper[m];
            sum + if roots == 2 { c64::new(2.0 * lambda.re, 0.0) } else { lambda }
        }) / count as f64;
        let accepted = |pairs: &[(c64, Vec<c64>)]| {
            pairs.iter().all(|(lambda, column)| residual(state, column, *lambda) <= RESIDUAL * norm)
        };
        let own_vectors = || -> Result<Vec<(c64, Vec<c64>)>, ModalError> {
            members
                .iter()
                .map(|&m| Ok((upper[m].0, null_space(state, upper[m].0, 1, real)?.remove(0))))
                .collect()
        };
        let mut merging = false;
        let mut clustered = false;
        let outcome = if count == 1 {
            // A lone root: faer's eigenvector where its residual is that of
            // a backward-stable solve, else the SVD's null vector.
            let (lambda, _, _) = upper[first];
            let mut column: Vec<c64> = (0..size).map(|i| eigen.U()[(i, origin[first])]).collect();
            if real {
                make_real(&mut column);
            }
            let length = column.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            column.iter_mut().for_each(|z| *z /= length);
            if length > 0.0
                && column.iter().all(|z| z.is_finite())
                && residual(state, &column, lambda) <= LONE_RESIDUAL * size as f64 * f64::EPSILON * norm
            {
                Group::Pairs(vec![(lambda, column)])
            } else {
                Group::Pairs(own_vectors()?)
            }
        } else {
            // A group is judged on its invariant subspace, which is well
            // determined however close its roots are: the p smallest
            // singular vectors of A − λ̄I, sharpened, and Rayleigh–Ritz
            // on it. Deciding by the roots' own null vectors first let a
            // repeated root (the wagon's two bogies pitching, split by
            // 10⁻¹³) keep two vectors that rounding chose (κ 12.8 instead
            // of 2.9); merging close roots by a gap put their spread times
            // t into every phase (three bodies 6·10⁻¹² apart in mass:
            // 2.5·10⁻⁹ of the peak over 2 s).
            match ritz_pairs(state, mean, count, real, norm)? {
                // Distinct roots, exactly.
                (Ritz::Separated(ritz), _) if accepted(&ritz) => {
                    clustered = true;
                    Group::Pairs(ritz)
                }
                // A repeated root (T scalar to rounding): one root, its
                // eigenspace orthonormal, so the basis stays as well
                // conditioned as the problem.
                (Ritz::Repeated { pairs, spread: rounding }, _) => {
                    merging = true;
                    decomposition.merged_spread = decomposition.merged_spread.max(rounding);
                    Group::Pairs(pairs)
                }
                // Ritz vectors ill conditioned: the roots' own null
                // vectors where those are well conditioned as a set (close
                // distinct roots), else a nearly defective group, kept
                // whole in its Schur form (exact however defective).
                // A group whose subspace is not invariant alone (part of
                // a wider cluster) waits for the second pass to join it
                // to the rest.
                (_, subspace) => {
                    let own = if straddling { None } else { Some(own_vectors()?) };
                    match own {
                        Some(own)
                            if accepted(&own)
                                && set_condition(own.iter().map(|(_, column)| column))?
                                    <= DISTINCT_CONDITION =>
                        {
                            Group::Pairs(own)
                        }
                        _ => match schur_block(state, subspace, mean, real, norm) {
                            Ok(block) => Group::Block(block),
                            Err(error) => {
                                let vectors = members
                                    .iter()
                                    .map(|&m| {
                                        let lambda = upper[m].0;
                                        Ok((
                                            lambda,
                                            null_space(state, lambda, 1, lambda.im == 0.0)?.remove(0),
                                        ))
                                    })
                                    .collect::<Result<_, ModalError>>()?;
                                Group::Pending(vectors, error)
                            }
                        },
                    }
                }
            }
        };
        units.push(Unit { real, outcome, merging, clustered, multiplicity: members.len() });
    }
    let units = join_ill_conditioned(state, units, reference, norm)?;
    for unit in units {
        let Unit { real, outcome, merging, clustered, multiplicity } = unit;
        let pairs = match outcome {
            Group::Pairs(pairs) => pairs,
            Group::Pending(_, error) => return Err(error),
            Group::Block((columns, triangular, residual)) => {
                let first = decomposition.kept.len();
                for (i, column) in columns.into_iter().enumerate() {
                    decomposition.kept_columns.push(decomposition.columns.len());
                    decomposition.merged.push(false);
                    decomposition.clustered.push(true);
                    let lambda = triangular[(i, i)];
                    if real {
                        decomposition.kept.push((lambda, 1.0));
                        decomposition.columns.push(column);
                    } else {
                        decomposition.kept.push((lambda, 2.0));
                        let conjugate = column.iter().map(|z| z.conj()).collect();
                        decomposition.columns.push(column);
                        decomposition.columns.push(conjugate);
                    }
                }
                decomposition.blocks.push(StateBlock::new(first, triangular, residual));
                continue;
            }
        };
        for (lambda, column) in pairs {
            let residual = residual(state, &column, lambda);
            if residual > RESIDUAL * norm {
                return Err(ModalError::DefectiveEigenvalue {
                    eigenvalue: lambda,
                    multiplicity,
                    residual: residual / norm,
                });
            }
            decomposition.kept_columns.push(decomposition.columns.len());
            decomposition.merged.push(merging);
            decomposition.clustered.push(clustered);
            if real {
                decomposition.kept.push((lambda, 1.0));
                decomposition.columns.push(column);
            } else {
                decomposition.kept.push((lambda, 2.0));
                let conjugate = column.iter().map(|z| z.conj()).collect();
                decomposition.columns.push(column);
                decomposition.columns.push(conjugate);
            }
        }
    }
    if decomposition.columns.len() != size {
        return Err(ModalError::NoConvergence { what: "state matrix (unpaired roots)" });
    }
    Ok(decomposition)
}

/// One group of close roots as first judged, before
/// [`join_ill_conditioned`].
struct Unit {
    real: bool,
    outcome: Group,
    merging: bool,
    clustered: bool,
    /// The number of kept roots it was formed from, for a refusal's message.
    multiplicity: usize,
}

/// The roots' eigenvectors, each in its own scale, are taken as
/// independent while their condition as a set (κ₂ of the unit columns) is
/// at most this: an expansion on nearly dependent vectors loses about κ²ε
/// to their cancelling coefficients. Above it the most nearly dependent
/// set of roots (the large entries of the smallest singular vector) is
/// one nearly defective group, however far apart its roots are. Two
/// bodies 4·10⁻¹¹ apart in mass, each 3·10⁻⁹ above critical damping and
/// weakly coupled, have four roots within 1.7·10⁻⁴ of each other (far
/// outside the 10⁻⁶ of [`NEAR`]) with vectors of κ ≈ 2.6·10⁴, and were
/// 2.9·10⁻⁹ of the peak off with a stated accuracy of 8·10⁻¹¹.
pub(crate) const SET_CONDITION: f64 = 1e3;

/// A join removes a set's ill-conditioning when its block's own
/// eigenvectors are better conditioned than the set by at least this.
const REMOVED: f64 = 10.0;

/// A root takes part in the most nearly dependent set when its entry in
/// the smallest singular vector is at least this fraction of the largest.
const PARTICIPATION: f64 = 0.1;

/// A state column `(u, λu/ω_ref)` rescaled to `(u, λu/|λ|)` and to unit
/// length: roots are compared in their own scales, not ω_ref's (a soft
/// mode's pair (u, ±small) would look parallel under a large ω_ref, which
/// costs the expansion nothing).
fn own_scale(column: &[c64], reference: f64, lambda: c64) -> Vec<c64> {
    let half = column.len() / 2;
    let own = lambda.norm();
    let factor = if own > 0.0 { reference / own } else { 1.0 };
    let mut scaled: Vec<c64> =
        column[..half].iter().copied().chain(column[half..].iter().map(|z| z * factor)).collect();
    let length = scaled.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    scaled.iter_mut().for_each(|z| *z /= length);
    scaled
}

/// The second pass over the groups: while the roots' vectors, each in its
/// own scale, are nearly dependent as a set ([`SET_CONDITION`]), the
/// groups of the most nearly dependent roots are joined into one Schur
/// block — a complex root nearly parallel to its own conjugate (a pair
/// just short of critical damping) on its own, as a real group of two. A
/// block with any real member is real, its complex members' conjugates
/// joining it. Repeated roots (an orthonormal eigenspace) and blocks
/// already formed are left as they are.
fn join_ill_conditioned(
    state: &Mat<f64>,
    mut units: Vec<Unit>,
    reference: f64,
    norm: f64,
) -> Result<Vec<Unit>, ModalError> {
    let size = state.nrows();
    for _ in 0..units.len() {
        // Every column of the basis in its own scale: (unit, conjugate?).
        let mut owners: Vec<(usize, bool)> = Vec::new();
        let mut columns: Vec<Vec<c64>> = Vec::new();
        for (index, unit) in units.iter().enumerate() {
            // (root, column, whether its conjugate is a column too)
            let roots: Vec<(c64, &Vec<c64>, bool)> = match &unit.outcome {
                Group::Pairs(pairs) | Group::Pending(pairs, _) => {
                    pairs.iter().map(|(lambda, column)| (*lambda, column, lambda.im != 0.0)).collect()
                }
                Group::Block((vectors, triangular, _)) => vectors
                    .iter()
                    .enumerate()
                    .map(|(i, column)| (triangular[(i, i)], column, !unit.real))
                    .collect(),
            };
            for (lambda, column, with_conjugate) in roots {
                owners.push((index, false));
                columns.push(own_scale(column, reference, lambda));
                if with_conjugate {
                    let conjugate: Vec<c64> = column.iter().map(|z| z.conj()).collect();
                    owners.push((index, true));
                    columns.push(own_scale(&conjugate, reference, lambda.conj()));
                }
            }
        }
        if columns.len() < 2 {
            break;
        }
        let matrix = Mat::from_fn(size, columns.len(), |i, j| columns[j][i]);
        let last = columns.len() - 1;
        let well_conditioned =
            |largest: f64, smallest: f64| smallest > 0.0 && largest / smallest <= SET_CONDITION;
        // Nearly every basis's set is well conditioned: its singular values
        // alone say so, at about half the cost of the SVD with its vectors.
        let values = matrix
            .singular_values()
            .map_err(|_| ModalError::NoConvergence { what: "singular values of the eigenvectors" })?;
        if well_conditioned(values[0], values[last]) {
            break;
        }
        let (singular, right) = right_singular(matrix.as_ref())
            .ok_or(ModalError::NoConvergence { what: "singular values of the eigenvectors" })?;
        let (largest, smallest) = (singular[0].re, singular[last].re);
        if well_conditioned(largest, smallest) {
            break;
        }
        let weakest = right.col(last);
        let peak = (0..columns.len()).map(|j| weakest[j].norm()).fold(0.0, f64::max);
        let mut involved: Vec<usize> = (0..columns.len())
            .filter(|&j| weakest[j].norm() >= PARTICIPATION * peak)
            .map(|j| owners[j].0)
            .collect();
        involved.sort_unstable();
        involved.dedup();
        // A repeated root is left as it is on its own, but joins a set it
        // is nearly dependent with: two bodies' nearly defective pairs at
        // one frequency are two repeated roots, each with an orthonormal
        // eigenspace, whose union is nearly defective (κ 7.8·10⁴; kept
        // apart they were 1.5·10⁻⁹ of the peak off, stated 3·10⁻¹⁰).
        if involved.len() < 2 {
            involved.retain(|&index| !units[index].merging);
        }
        // A set touching only repeated roots, one block or one real root
        // is as good as it gets here (the closed form's condition check
        // has the last word); one complex root alone becomes a block with
        // its own conjugate; a pending group alone (its own subspace was
        // not invariant) is joined to its nearest neighbours below.
        let settled = |index: usize| match &units[index].outcome {
            Group::Pending(..) => false,
            Group::Pairs(pairs) => pairs.len() == 1 && pairs[0].0.im == 0.0,
            Group::Block(_) => true,
        };
        if involved.is_empty() || (involved.len() == 1 && settled(involved[0])) {
            break;
        }
        let conjugate_too = involved.iter().any(|&index| {
            owners
                .iter()
                .zip(weakest.iter())
                .filter(|((owner, _), _)| *owner == index)
                .any(|((_, conjugate), v)| *conjugate && v.norm() >= PARTICIPATION * peak)
        });
        // Join, and where the joined subspace is still not invariant (a
        // cluster whose nilpotent part is large beside its distance to the
        // next roots), take in the nearest group and try again.
        let joined = loop {
            let real = conjugate_too || involved.iter().any(|&index| units[index].real);
            match join(state, &units, &involved, real, norm) {
                Ok(unit) => break unit,
                Err(error) => match nearest(&units, &involved) {
                    Some(next)
                        if involved.iter().map(|&index| dimension(&units[index])).sum::<usize>()
                            < MAX_BLOCK =>
                    {
                        involved.push(next)
                    }
                    _ => return Err(error),
                },
            }
        };
        // A join that removed nothing: R's own eigenvectors bound the
        // block better than Van Loan's sum does (κ(V_R) below it: distinct
        // roots, not a defect), and they are still about as ill
        // conditioned as the set was (thirty coupled bodies: a block of 24
        // with κ(V_R) = 998 from a set of 1193, Van Loan's hump 6·10¹⁸).
        // The block is only the span of the same nearly dependent vectors,
        // and its drift bound refused a record the roots' own vectors
        // answer to 4·10⁻¹³ of the peak: they keep them, and the joining
        // ends. (A join of a repeated root's parallel null vectors leaves
        // κ(V_R) ≈ 1 from a set of 10¹⁶, and stands.)
        if let Group::Block((_, triangular, _)) = &joined.outcome {
            let pending = involved.iter().any(|&index| matches!(units[index].outcome, Group::Pending(..)));
            let condition = crate::triangular_eigenvector_condition(triangular.as_ref());
            let defect = crate::triangular_growth(triangular.as_ref(), f64::INFINITY, f64::INFINITY);
            if !pending && defect > condition && condition * REMOVED > largest / smallest {
                break;
            }
        }
        involved.sort_unstable();
        let first = involved[0];
        for &index in involved.iter().rev() {
            units.remove(index);
        }
        units.insert(first, joined);
    }
    Ok(units)
}

/// The roots a group stands for (a complex root and its conjugate
/// counted once: the block's size if it joins a complex block).
fn dimension(unit: &Unit) -> usize {
    unit_roots(unit).len()
}

/// The roots of a group, each as often as it is a root of A (a complex
/// group's conjugates are not listed).
fn unit_roots(unit: &Unit) -> Vec<c64> {
    match &unit.outcome {
        Group::Pairs(pairs) | Group::Pending(pairs, _) => pairs.iter().map(|(lambda, _)| *lambda).collect(),
        Group::Block((_, triangular, _)) => (0..triangular.nrows()).map(|i| triangular[(i, i)]).collect(),
    }
}

/// The group (not a repeated root, not yet in `involved`) with a root
/// nearest to one of `involved`'s.
fn nearest(units: &[Unit], involved: &[usize]) -> Option<usize> {
    let inside: Vec<c64> = involved
        .iter()
        .flat_map(|&index| unit_roots(&units[index]))
        .flat_map(|lambda| [lambda, lambda.conj()])
        .collect();
    (0..units.len())
        .filter(|index| !involved.contains(index) && !units[*index].merging)
        .map(|index| {
            let distance = unit_roots(&units[index])
                .iter()
                .flat_map(|lambda| inside.iter().map(move |other| (lambda - other).norm()))
                .fold(f64::INFINITY, f64::min);
            (index, distance)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(index, _)| index)
}

/// The groups `involved` joined into one Schur block (real or complex):
/// its subspace from their vectors (a complex root's real and imaginary
/// parts in a real block; a real block's Schur vectors, which are complex,
/// by a real orthonormal basis of their span), orthonormalised and
/// sharpened by [`schur_block`].
fn join(
    state: &Mat<f64>,
    units: &[Unit],
    involved: &[usize],
    real: bool,
    norm: f64,
) -> Result<Unit, ModalError> {
    let size = state.nrows();
    let real_part = |column: &[c64]| -> Vec<c64> { column.iter().map(|z| c64::new(z.re, 0.0)).collect() };
    let imaginary_part =
        |column: &[c64]| -> Vec<c64> { column.iter().map(|z| c64::new(z.im, 0.0)).collect() };
    let mut vectors: Vec<Vec<c64>> = Vec::new();
    let mut total = c64::new(0.0, 0.0);
    let mut multiplicity = 0;
    for &index in involved {
        let unit = &units[index];
        multiplicity += unit.multiplicity;
        match &unit.outcome {
            Group::Pairs(pairs) | Group::Pending(pairs, _) => {
                for (lambda, column) in pairs {
                    if real && lambda.im != 0.0 {
                        vectors.push(real_part(column));
                        vectors.push(imaginary_part(column));
                        total += c64::new(2.0 * lambda.re, 0.0);
                    } else {
                        vectors.push(column.clone());
                        total += *lambda;
                    }
                }
            }
            Group::Block((columns, triangular, _)) => {
                let p = columns.len();
                let trace = (0..p).fold(c64::new(0.0, 0.0), |sum, i| sum + triangular[(i, i)]);
                if !real {
                    vectors.extend(columns.iter().cloned());
                    total += trace;
                } else if !unit.real {
                    for column in columns {
                        vectors.push(real_part(column));
                        vectors.push(imaginary_part(column));
                    }
                    total += c64::new(2.0 * trace.re, 0.0);
                } else {
                    // A real subspace: its span's real basis, the p leading
                    // left singular vectors of [Re Q, Im Q].
                    let parts = Mat::from_fn(size, 2 * p, |i, j| {
                        if j < p { columns[j][i].re } else { columns[j - p][i].im }
                    });
                    let svd = parts
                        .thin_svd()
                        .map_err(|_| ModalError::NoConvergence { what: "a real basis of a block" })?;
                    for j in 0..p {
                        vectors.push((0..size).map(|i| c64::new(svd.U()[(i, j)], 0.0)).collect());
                    }
                    total += c64::new(trace.re, 0.0);
                }
            }
        }
    }
    let count = vectors.len();
    let start = Mat::from_fn(size, count, |i, j| vectors[j][i]);
    let subspace = start.qr().compute_thin_Q();
    let block = schur_block(state, subspace, total / count as f64, real, norm)?;
    Ok(Unit { real, outcome: Group::Block(block), merging: false, clustered: true, multiplicity })
}

/// A nearly defective group's Schur vectors, R and ‖A Q − Q R‖_F.
type SchurGroup = (Vec<Vec<c64>>, Mat<c64>, f64);

/// What a group of close roots becomes.
enum Group {
    /// Each root with its own eigenvector, or a repeated root with an
    /// orthonormal basis of its eigenspace.
    Pairs(Vec<(c64, Vec<c64>)>),
    /// A nearly defective group kept whole ([`StateBlock`]): its Schur
    /// vectors, R, and ‖A Q − Q R‖_F.
    Block(SchurGroup),
    /// A nearly defective group whose own subspace was not invariant (it
    /// is part of a wider cluster): its roots' own vectors, for the second
    /// pass to join, and the refusal if nothing joins it.
    Pending(Vec<(c64, Vec<c64>)>, ModalError),
}

/// A block is accepted when its subspace is invariant to this many
/// roundings of ‖A‖ per state dimension: a subspace off by more (a
/// neighbouring group's part left in it, 2·10⁻⁹ of ‖A‖ next to a block
/// 1.8·10⁻⁵ away) carries that error into the response when the state is
/// projected on it, which no phase rule sees (2·10⁻⁹ of the peak). Such a
/// group is joined to its nearest neighbours instead.
const BLOCK_RESIDUAL: f64 = 64.0;

/// The largest block the joining of groups builds (each sample of a
/// block costs the exponential of a 3p × 3p matrix): a cluster that
/// needs a larger one is refused with its reason.
const MAX_BLOCK: usize = 12;

/// Subspace inverse-iteration steps at most that sharpen a nearly
/// defective group's invariant subspace (each shrinks the other roots'
/// part by the shift's distance to the group over theirs, at least 10³).
const BLOCK_STEPS: usize = 12;

/// A nearly defective group's Schur block: its invariant subspace (from
/// Rayleigh–Ritz, `subspace`, sharpened by inverse iteration at a shift
/// 10⁻⁹‖A‖ off the group's mean, where the LU of a defective root's
/// `A − λ̄I` is not singular to the last bit), `T = QᴴAQ` and its Schur
/// form `T = U R Uᴴ`, the columns `Q U`. Refused as defective where the
/// subspace is not invariant to [`BLOCK_RESIDUAL`] roundings of ‖A‖ per state dimension.
fn schur_block(
    state: &Mat<f64>,
    subspace: Mat<c64>,
    mean: c64,
    real: bool,
    norm: f64,
) -> Result<SchurGroup, ModalError> {
    let size = state.nrows();
    let count = subspace.ncols();
    let complex = Mat::from_fn(size, size, |i, j| c64::new(state[(i, j)], 0.0));
    let invariance = |basis: &Mat<c64>| {
        let image = &complex * basis;
        let projected = basis.adjoint() * &image;
        let residual = (&image - basis * &projected).norm_l2();
        (projected, residual)
    };
    let mut basis = subspace;
    let (mut projected, mut residual) = invariance(&basis);
    let shift = mean + c64::new(1e-9 * norm, 0.0);
    let shifted =
        Mat::from_fn(size, size, |i, j| complex[(i, j)] - if i == j { shift } else { c64::new(0.0, 0.0) });
    let factor = shifted.partial_piv_lu();
    for _ in 0..BLOCK_STEPS {
        if residual <= 4.0 * size as f64 * f64::EPSILON * norm {
            break;
        }
        let next = faer::linalg::solvers::Solve::solve(&factor, &basis);
        if !next.as_ref().is_all_finite() {
            break;
        }
        let next = if real { Mat::from_fn(size, count, |i, j| c64::new(next[(i, j)].re, 0.0)) } else { next };
        let next = next.qr().compute_thin_Q();
        let (next_projected, next_residual) = invariance(&next);
        if next_residual >= residual {
            break;
        }
        (basis, projected, residual) = (next, next_projected, next_residual);
    }
    let (unitary, triangular) = crate::schur::small_schur(&projected)
        .ok_or(ModalError::NoConvergence { what: "Schur form of a nearly defective group" })?;
    let basis = &basis * &unitary;
    let residual = (&complex * &basis - &basis * &triangular).norm_l2();
    if residual > BLOCK_RESIDUAL * size as f64 * f64::EPSILON * norm {
        let lambda = (0..count).fold(c64::new(0.0, 0.0), |sum, i| sum + triangular[(i, i)]) / count as f64;
        return Err(ModalError::DefectiveEigenvalue {
            eigenvalue: lambda,
            multiplicity: count,
            residual: residual / norm,
        });
    }
    let columns = (0..count).map(|j| (0..size).map(|i| basis[(i, j)]).collect()).collect();
    Ok((columns, triangular, residual))
}

/// The `count` smallest right singular vectors of `A − λ I`, unit length;
/// for a real root, made real (the phase of each vector's largest entry
/// removed).
fn null_space(state: &Mat<f64>, lambda: c64, count: usize, real: bool) -> Result<Vec<Vec<c64>>, ModalError> {
    let size = state.nrows();
    let shifted = Mat::from_fn(size, size, |i, j| {
        c64::new(state[(i, j)], 0.0) - if i == j { lambda } else { c64::new(0.0, 0.0) }
    });
    let (_, right) = right_singular(shifted.as_ref())
        .ok_or(ModalError::NoConvergence { what: "null space of A − λI" })?;
    // Singular values come in nonincreasing order: the null space is last.
    Ok((0..count)
        .map(|slot| {
            let index = size - 1 - slot;
            let mut column: Vec<c64> = (0..size).map(|i| right[(i, index)]).collect();
            if real {
                make_real(&mut column);
            }
            let length = column.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            column.iter_mut().for_each(|z| *z /= length);
            column
        })
        .collect())
}

/// The singular values of `matrix` (nonincreasing, as the diagonal's
/// entries) and its right singular vectors, or None where the SVD does not
/// converge: faer's SVD without the left vectors, which no caller reads
/// (one SVD per close root of every contact regime's basis).
fn right_singular<T: faer::traits::ComplexField>(matrix: MatRef<'_, T>) -> Option<(Vec<T>, Mat<T>)> {
    use faer::diag::Diag;
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::svd::{ComputeSvdVectors, svd, svd_scratch};
    let (rows, columns) = matrix.shape();
    let mut singular = Diag::<T>::zeros(rows.min(columns));
    let mut right = Mat::<T>::zeros(columns, columns);
    let scratch = svd_scratch::<T>(
        rows,
        columns,
        ComputeSvdVectors::No,
        ComputeSvdVectors::Full,
        Par::Seq,
        Default::default(),
    );
    let mut buffer = MemBuffer::new(scratch);
    svd(
        matrix,
        singular.as_mut(),
        None,
        Some(right.as_mut()),
        Par::Seq,
        MemStack::new(&mut buffer),
        Default::default(),
    )
    .ok()?;
    Some(((0..rows.min(columns)).map(|i| singular[i].clone()).collect(), right))
}

/// What Rayleigh–Ritz makes of a close group ([`ritz_pairs`]).
enum Ritz {
    /// Distinct roots, each with its Ritz vector.
    Separated(Vec<(c64, Vec<c64>)>),
    /// One repeated root: `T` is scalar to rounding. The mean of the Ritz
    /// values with the subspace's orthonormal columns, and how far `T` is
    /// from scalar (‖T − μ̄I‖_F, which bounds every e^{λτ}'s drift rate).
    Repeated { pairs: Vec<(c64, Vec<c64>)>, spread: f64 },
    /// Ill-conditioned Ritz vectors (a nearly defective group), or Ritz
    /// values of a real group that are not real.
    Defective,
}

/// `T` within this many roundings of ‖A‖ per row of the state of a scalar
/// matrix is one repeated root: forming `QᴴAQ` alone rounds by about
/// size·ε‖A‖.
const SCALAR_ROUNDING: f64 = 64.0;

/// Rayleigh–Ritz on the invariant subspace of a group of `count` roots
/// around `mean`: the subspace from the smallest singular vectors of
/// `A − λ̄ I`, sharpened by two steps of subspace inverse iteration (each
/// shrinks what it holds of the other roots' vectors by the group's spread
/// over their distance), then `T = Qᴴ A Q` (count × count): scalar to
/// rounding (a repeated root), or diagonalised where its eigenvectors are
/// well conditioned (κ₂ ≤ [`DISTINCT_CONDITION`]). `norm` is ‖A‖₂.
fn ritz_pairs(
    state: &Mat<f64>,
    mean: c64,
    count: usize,
    real: bool,
    norm: f64,
) -> Result<(Ritz, Mat<c64>), ModalError> {
    let size = state.nrows();
    let mut basis = if real {
        // A real group's subspace from the real SVD: taking each complex
        // singular vector's phase out one by one need not keep a cluster
        // of nearly equal singular values' span.
        let shifted = Mat::from_fn(size, size, |i, j| state[(i, j)] - if i == j { mean.re } else { 0.0 });
        let (_, right) = right_singular(shifted.as_ref())
            .ok_or(ModalError::NoConvergence { what: "null space of A − λI" })?;
        Mat::from_fn(size, count, |i, j| c64::new(right[(i, size - count + j)], 0.0))
    } else {
        let start = null_space(state, mean, count, real)?;
        Mat::from_fn(size, count, |i, j| start[j][i])
    };
    let shifted = Mat::from_fn(size, size, |i, j| {
        c64::new(state[(i, j)], 0.0) - if i == j { mean } else { c64::new(0.0, 0.0) }
    });
    let factor = shifted.partial_piv_lu();
    for _ in 0..2 {
        let next = faer::linalg::solvers::Solve::solve(&factor, &basis);
        // A shift exact to the last bit makes the solve overflow: the
        // subspace is then as good as it gets.
        if !next.as_ref().is_all_finite() {
            break;
        }
        let next = if real { Mat::from_fn(size, count, |i, j| c64::new(next[(i, j)].re, 0.0)) } else { next };
        basis = next.qr().compute_thin_Q();
    }
    let image = Mat::from_fn(size, count, |i, j| {
        (0..size).fold(c64::new(0.0, 0.0), |sum, k| sum + basis[(k, j)] * state[(i, k)])
    });
    let projected = basis.adjoint() * &image;
    let trace = (0..count).fold(c64::new(0.0, 0.0), |sum, i| sum + projected[(i, i)]);
    let centre = trace / count as f64;
    let centre = if real { c64::new(centre.re, 0.0) } else { centre };
    let off_scalar = (0..count)
        .flat_map(|i| (0..count).map(move |j| (i, j)))
        .map(|(i, j)| (projected[(i, j)] - if i == j { centre } else { c64::new(0.0, 0.0) }).norm_sqr())
        .sum::<f64>()
        .sqrt();
    let column = |j: usize| -> Vec<c64> { (0..size).map(|i| basis[(i, j)]).collect() };
    if off_scalar <= SCALAR_ROUNDING * size as f64 * f64::EPSILON * norm {
        let pairs = (0..count).map(|j| (centre, column(j))).collect();
        return Ok((Ritz::Repeated { pairs, spread: off_scalar }, basis));
    }
    let eigen =
        projected.eigen().map_err(|_| ModalError::NoConvergence { what: "Ritz values of a close group" })?;
    let mut pairs = Vec::with_capacity(count);
    for slot in 0..count {
        let mut lambda = eigen.S()[slot];
        if real {
            if lambda.im.abs() > REAL_TOLERANCE * lambda.norm() {
                return Ok((Ritz::Defective, basis));
            }
            lambda = c64::new(lambda.re, 0.0);
        }
        let mut column: Vec<c64> = (0..size)
            .map(|i| (0..count).fold(c64::new(0.0, 0.0), |sum, k| sum + basis[(i, k)] * eigen.U()[(k, slot)]))
            .collect();
        if real {
            make_real(&mut column);
        }
        let length = column.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        column.iter_mut().for_each(|z| *z /= length);
        pairs.push((lambda, column));
    }
    let condition = set_condition(pairs.iter().map(|(_, column)| column))?;
    Ok((if condition <= DISTINCT_CONDITION { Ritz::Separated(pairs) } else { Ritz::Defective }, basis))
}

/// Removes the phase of a real vector's largest entry, keeping the real
/// parts.
fn make_real(column: &mut [c64]) {
    let peak = column
        .iter()
        .copied()
        .fold(c64::new(0.0, 0.0), |best, z| if z.norm() > best.norm() { z } else { best });
    if peak.norm() > 0.0 {
        let phase = peak.conj() / peak.norm();
        column.iter_mut().for_each(|z| *z = c64::new((*z * phase).re, 0.0));
    }
}

/// ‖A w − λ w‖.
fn residual(state: &Mat<f64>, column: &[c64], lambda: c64) -> f64 {
    let size = state.nrows();
    (0..size)
        .map(|i| {
            let image = (0..size).fold(c64::new(0.0, 0.0), |sum, j| sum + column[j] * state[(i, j)]);
            (image - column[i] * lambda).norm_sqr()
        })
        .sum::<f64>()
        .sqrt()
}

/// κ₂ of unit columns taken together (∞ where they are dependent).
fn set_condition<'a>(columns: impl Iterator<Item = &'a Vec<c64>>) -> Result<f64, ModalError> {
    let columns: Vec<&Vec<c64>> = columns.collect();
    let matrix = Mat::from_fn(columns[0].len(), columns.len(), |i, j| columns[j][i]);
    let singular = matrix
        .singular_values()
        .map_err(|_| ModalError::NoConvergence { what: "singular values of close eigenvectors" })?;
    let smallest = singular[columns.len() - 1];
    Ok(if smallest > 0.0 { singular[0] / smallest } else { f64::INFINITY })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lone root's vector from faer's decomposition is the SVD's null
    /// vector of `A − λI` up to a unit phase (an independent route), on a
    /// damped nine-mode plate's state matrix with coupled, distinct modes;
    /// and it is faer's, not the null vector itself (the cheap route is
    /// taken).
    #[test]
    fn a_lone_roots_vector_is_the_null_vector_of_its_shifted_matrix() {
        let n = 9;
        let stiffness = Mat::from_fn(n, n, |i, j| {
            if i == j { ((i + 1) * (i + 1)) as f64 } else { 0.05 / (1.0 + (i + j) as f64) }
        });
        let damping = Mat::from_fn(n, n, |i, j| if i == j { 0.02 * (i + 1) as f64 } else { 0.004 });
        let state = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, false) => f64::from(u8::from(j - n == i)),
            (false, true) => -stiffness[(i - n, j)],
            (false, false) => -damping[(i - n, j - n)],
            (true, true) => 0.0,
        });
        let eigen = state_eigen(&state, 1.0).expect("distinct roots");
        assert_eq!(eigen.kept.len(), n, "nine underdamped pairs");
        let mut from_faer = 0;
        for (&(lambda, _), &column) in eigen.kept.iter().zip(&eigen.kept_columns) {
            let ours = &eigen.columns[column];
            let null = null_space(&state, lambda, 1, false).expect("an SVD").remove(0);
            let overlap = ours.iter().zip(&null).fold(c64::new(0.0, 0.0), |sum, (a, b)| sum + a.conj() * b);
            // Both unit vectors of a simple root's eigenspace, each to a few
            // ε over the root's separation (≥ 1 here).
            assert!((overlap.norm() - 1.0).abs() < 1e-12, "λ = {lambda}: |⟨v, w⟩| = {}", overlap.norm());
            from_faer += usize::from(ours != &null);
        }
        assert!(from_faer > 0, "every vector was the SVD's: the lone-root route was not taken");
    }

    /// The right singular vectors without the left ones are faer's full
    /// SVD's, bit for bit: the null vectors, and so every damped basis,
    /// are what they were with the left vectors formed.
    #[test]
    fn right_singular_vectors_are_the_full_svds() {
        // Deterministic, unstructured entries (a linear congruence), for a
        // square and a tall matrix, real and complex.
        let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = move || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for (rows, columns) in [(18, 18), (18, 11), (40, 40)] {
            let real = Mat::from_fn(rows, columns, |_, _| next());
            let complex = Mat::from_fn(rows, columns, |_, _| c64::new(next(), next()));
            let full = real.svd().expect("an SVD");
            let (singular, right) = right_singular(real.as_ref()).expect("an SVD");
            assert_eq!(right, full.V().to_owned(), "real {rows}×{columns}");
            assert!(singular.iter().zip(full.S().column_vector().iter()).all(|(a, b)| a == b));
            let full = complex.svd().expect("an SVD");
            let (singular, right) = right_singular(complex.as_ref()).expect("an SVD");
            assert_eq!(right, full.V().to_owned(), "complex {rows}×{columns}");
            assert!(singular.iter().zip(full.S().column_vector().iter()).all(|(a, b)| a == b));
        }
    }
}
