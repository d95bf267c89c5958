//! The exact response of one channel inside an anchor's interval, with
//! its first two time derivatives (for Newton's method), and the rigorous
//! bounds on its curvature between samples that decide where the summary
//! refines.

use crate::basis::ModalBasis;
use crate::map::{Feature, OutputMap};
use crate::phi::exp_phi;
use crate::trajectory::{Anchor, Instant, Trajectory};
use faer::c64;

/// Per channel of `channel_maps` (each one map per regime, one channel)
/// and per anchor of `trajectory`: a bound on the channel's second time
/// derivative over the anchor's interval. Within an interval a modal
/// coordinate is `z(τ) = e^{λτ} z₀ + τφ₁(λτ) g₀ + τ²φ₂(λτ) g₁`, so
/// `z''(τ) = e^{λτ} (λ² z₀ + λ g₀ + g₁)`, of modulus at most
/// `|λ² z₀ + λ g₀ + g₁|` (Re λ ≤ 0; the growth is kept where it is not);
/// a rigid coordinate's p'' = f₀ + f₁τ and (p')'' = f₁; heights are linear
/// and their rates constant. One pass over the anchors for every channel:
/// each anchor's basis is read once.
pub(super) fn curvature_bounds(
    trajectory: &Trajectory<'_>,
    channel_maps: &[Vec<OutputMap>],
) -> Vec<Vec<f64>> {
    let anchors = &trajectory.anchors;
    let mut bounds: Vec<Vec<f64>> = channel_maps.iter().map(|_| Vec::with_capacity(anchors.len())).collect();
    for (index, anchor) in anchors.iter().enumerate() {
        let span = anchors.get(index + 1).map_or(trajectory.end(), |next| next.time) - anchor.time;
        let basis = trajectory.basis_of(anchor);
        for (maps, list) in channel_maps.iter().zip(&mut bounds) {
            list.push(curvature_bound(&basis, anchor, span, &maps[anchor.regime]));
        }
    }
    bounds
}

/// The bound of [`curvature_bounds`] for one channel's map over one
/// anchor's interval, `span` long.
fn curvature_bound(basis: &ModalBasis, anchor: &Anchor, span: f64, map: &OutputMap) -> f64 {
    map.features
        .iter()
        .enumerate()
        .map(|(f, feature)| {
            let coefficient = map.coefficients[(f, 0)].abs();
            coefficient
                * match *feature {
                    Feature::Real(k) | Feature::Imaginary(k) => match basis.block_of(k) {
                        Some((block, _)) => block_curvature(block, anchor) * block.growth(span),
                        None => {
                            let lambda = basis.eigenvalues[k];
                            let growth = (lambda.re * span).exp().max(1.0);
                            growth
                                * (lambda * lambda * anchor.state[k]
                                    + lambda * anchor.forcing[k]
                                    + anchor.forcing_slope[k])
                                    .norm()
                        }
                    },
                    Feature::Rigid(j) => {
                        anchor.rigid_forcing[j].abs() + anchor.rigid_forcing_slope[j].abs() * span
                    }
                    Feature::RigidRate(j) => anchor.rigid_forcing_slope[j].abs(),
                    Feature::Height(_) | Feature::Rate(_) => 0.0,
                }
        })
        .sum()
}

/// ‖z''(0)‖ of a block's coordinates at an anchor, `R (R z₀ + g₀) + g₁`:
/// its z'' at any later time of the interval is `e^{Rs}` times it.
fn block_curvature(block: &crate::ModeBlock, anchor: &Anchor) -> f64 {
    let range = block.range();
    let rate = block.apply(&anchor.state[range.clone()]);
    let rate: Vec<c64> = rate.iter().zip(&anchor.forcing[range.clone()]).map(|(a, b)| a + b).collect();
    let curvature = block.apply(&rate);
    curvature.iter().zip(&anchor.forcing_slope[range]).map(|(a, b)| (a + b).norm_sqr()).sum::<f64>().sqrt()
}

/// One channel of a trajectory, exactly, at any time: its [`Formula`] in
/// every regime.
pub(super) struct ExactChannel<'t, 'a> {
    trajectory: &'t Trajectory<'a>,
    formulas: Vec<Formula>,
}

impl<'t, 'a> ExactChannel<'t, 'a> {
    /// The channel of `channel_maps` (one map per regime, one channel).
    pub(super) fn new(trajectory: &'t Trajectory<'a>, channel_maps: &[OutputMap]) -> Self {
        ExactChannel { trajectory, formulas: channel_maps.iter().map(Formula::new).collect() }
    }

    /// The value and its first two derivatives at `time` (just after it at
    /// a breakpoint).
    pub(super) fn at(&self, time: f64) -> [f64; 3] {
        let anchor = &self.trajectory.anchors[self.trajectory.interval(Instant::at(time))];
        self.formulas[anchor.regime].at(&self.trajectory.basis_of(anchor), anchor, time - anchor.time)
    }
}

/// One channel in one regime, as `Re Σ c_k z_k` over the modes plus its
/// terms in the rigid coordinates and the inputs: the map's `Re z` and
/// `Im z` features of a mode merged into one complex coefficient, so that
/// each mode's exponential is evaluated once.
struct Formula {
    modes: Vec<(usize, c64)>,
    others: Vec<(Feature, f64)>,
    constant: f64,
}

impl Formula {
    pub(super) fn new(map: &OutputMap) -> Self {
        let mut modes: Vec<(usize, c64)> = Vec::new();
        let mut others = Vec::new();
        for (f, &feature) in map.features.iter().enumerate() {
            let coefficient = map.coefficients[(f, 0)];
            // Re(c z) = Re c Re z − Im c Im z.
            let (k, part) = match feature {
                Feature::Real(k) => (k, c64::new(coefficient, 0.0)),
                Feature::Imaginary(k) => (k, c64::new(0.0, -coefficient)),
                other => {
                    others.push((other, coefficient));
                    continue;
                }
            };
            match modes.iter_mut().find(|(mode, _)| *mode == k) {
                Some((_, c)) => *c += part,
                None => modes.push((k, part)),
            }
        }
        Formula { modes, others, constant: map.constants[0] }
    }

    /// The value and its first two derivatives τ after `anchor`:
    /// z = e^{λτ} z₀ + τφ₁ g₀ + τ²φ₂ g₁, z' = λz + g₀ + g₁τ, z'' = λz' + g₁.
    pub(super) fn at(&self, basis: &ModalBasis, anchor: &Anchor, tau: f64) -> [f64; 3] {
        let mut out = [self.constant, 0.0, 0.0];
        // A block's coordinates and their derivatives, all of them at once:
        // z' = R z + g₀ + g₁τ, z'' = R z' + g₁.
        let blocks: Vec<[Vec<c64>; 3]> = basis
            .blocks
            .iter()
            .map(|block| {
                let range = block.range();
                let z = block.propagate(&anchor.state, &anchor.forcing, &anchor.forcing_slope, tau);
                let rate: Vec<c64> = block
                    .apply(&z)
                    .into_iter()
                    .zip(range.clone())
                    .map(|(value, k)| value + anchor.forcing[k] + anchor.forcing_slope[k] * tau)
                    .collect();
                let curvature: Vec<c64> = block
                    .apply(&rate)
                    .into_iter()
                    .zip(range)
                    .map(|(value, k)| value + anchor.forcing_slope[k])
                    .collect();
                [z, rate, curvature]
            })
            .collect();
        for &(k, c) in &self.modes {
            if let Some((index, row)) = basis.block_index(k) {
                let [z, rate, curvature] = &blocks[index];
                out[0] += (c * z[row]).re;
                out[1] += (c * rate[row]).re;
                out[2] += (c * curvature[row]).re;
                continue;
            }
            let lambda = basis.eigenvalues[k];
            let (exp, phi1, phi2) = exp_phi(lambda * tau);
            let (g0, g1) = (anchor.forcing[k], anchor.forcing_slope[k]);
            let z = exp * anchor.state[k] + g0 * (phi1 * tau) + g1 * (phi2 * (tau * tau));
            let rate = lambda * z + g0 + g1 * tau;
            let curvature = lambda * rate + g1;
            out[0] += (c * z).re;
            out[1] += (c * rate).re;
            out[2] += (c * curvature).re;
        }
        for &(feature, a) in &self.others {
            let terms = match feature {
                Feature::Rigid(j) => {
                    let (p, rate, f0, f1) = (
                        anchor.rigid[j],
                        anchor.rigid_rate[j],
                        anchor.rigid_forcing[j],
                        anchor.rigid_forcing_slope[j],
                    );
                    [
                        p + rate * tau + f0 * (0.5 * tau * tau) + f1 * (tau * tau * tau / 6.0),
                        rate + f0 * tau + f1 * (0.5 * tau * tau),
                        f0 + f1 * tau,
                    ]
                }
                Feature::RigidRate(j) => {
                    let (rate, f0, f1) =
                        (anchor.rigid_rate[j], anchor.rigid_forcing[j], anchor.rigid_forcing_slope[j]);
                    [rate + f0 * tau + f1 * (0.5 * tau * tau), f0 + f1 * tau, f1]
                }
                Feature::Height(r) => [anchor.height_at(r, tau), anchor.rates[r], 0.0],
                Feature::Rate(r) => [anchor.rates[r], 0.0, 0.0],
                Feature::Real(_) | Feature::Imaginary(_) => unreachable!("modes are merged above"),
            };
            for (slot, term) in out.iter_mut().zip(terms) {
                *slot += a * term;
            }
        }
        out
    }
}
