//! Channels as linear maps of the modal state: every channel is
//! `Σ_k (a_k Re z_k + b_k Im z_k) + Σ_j (c_j p_j + d_j p'_j)
//! + Σ_r (e_r h_r + f_r h'_r) + constant`.
//!
//! With `q = Re Σ w v z + Φ₀ p`, `q' = Re Σ w v λ z + Φ₀ p'` and
//! `q'' = Re Σ w v λ² z + M⁻¹ (Ke h + Be h' + f)`, a channel row
//! (coefficients of q, q', q'', h, h') gives the modal coefficient
//! `c_k = w_k Σ_j (d_j + v_j λ_k + a_j λ_k²) V_jk` and contributes
//! `Re(c_k z_k) = Re c_k Re z_k − Im c_k Im z_k`.
//!
//! In a contact regime with flying wheels, the channels of a flying wheel's
//! link are not the linear model's rows: its force is zero, its spring's
//! deflection is the free deflection plus the relaxing part d (a real
//! modal coordinate of the regime), and its rise is `a·q − h − δ`
//! ([`Regime::flying_row`]).

use faer::{Mat, c64};
use railmodal_response::{Channel, ChannelRow, Measure, Subject, Wheel};

use crate::basis::ModalBasis;
use crate::contact::Regime;
#[cfg(test)]
use crate::trajectory::State;
use crate::trajectory::Trajectory;

/// One feature of the modal state and inputs that some channel uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Feature {
    /// Re z_k.
    Real(usize),
    /// Im z_k.
    Imaginary(usize),
    /// p_j.
    Rigid(usize),
    /// p'_j.
    RigidRate(usize),
    /// h_r.
    Height(usize),
    /// h'_r.
    Rate(usize),
}

/// A channel's row in a regime: the linear row, and the coefficient of each
/// relaxing wheel's d (by modal coordinate).
#[derive(Clone, Debug)]
pub(crate) struct RegimeRow {
    pub row: ChannelRow,
    pub relaxation: Vec<(usize, f64)>,
}

/// The row of `channel` in `regime` (whose wheels are `wheels`).
pub(crate) fn regime_row(regime: &Regime, wheels: &[Wheel], channel: &Channel) -> RegimeRow {
    if let Subject::Link(link) = channel.subject
        && matches!(channel.measure, Measure::Force | Measure::Deflection | Measure::Rise)
        && let Some(wheel) = wheels.iter().position(|wheel| wheel.link == link)
        && regime.flying[wheel]
    {
        return regime.flying_row(wheels, wheel, channel.measure, channel.row.input.len());
    }
    RegimeRow { row: channel.row.clone(), relaxation: Vec::new() }
}

/// The features the channels use and their coefficients.
#[derive(Clone, Debug)]
pub(crate) struct OutputMap {
    /// The features with a nonzero coefficient in some channel.
    pub features: Vec<Feature>,
    /// features × channels.
    pub coefficients: Mat<f64>,
    /// Each channel's constant.
    pub constants: Vec<f64>,
}

impl OutputMap {
    /// The map of `channels` in `regime`, whose basis is `basis`.
    pub(crate) fn new(regime: &Regime, basis: &ModalBasis, wheels: &[Wheel], channels: &[Channel]) -> Self {
        let rows: Vec<RegimeRow> =
            channels.iter().map(|channel| regime_row(regime, wheels, channel)).collect();
        Self::of_rows(basis, &rows)
    }

    /// The map of rows in a basis.
    pub(crate) fn of_rows(basis: &ModalBasis, rows: &[RegimeRow]) -> Self {
        let (n, m, p, r) = (basis.dofs(), basis.len(), basis.rigid_len(), basis.inputs());
        let all: Vec<Feature> = (0..m)
            .map(Feature::Real)
            .chain((0..m).map(Feature::Imaginary))
            .chain((0..p).map(Feature::Rigid))
            .chain((0..p).map(Feature::RigidRate))
            .chain((0..r).map(Feature::Height))
            .chain((0..r).map(Feature::Rate))
            .collect();
        let mut dense = Mat::<f64>::zeros(all.len(), rows.len());
        let mut constants = Vec::with_capacity(rows.len());
        for (c, regime_row) in rows.iter().enumerate() {
            let row = &regime_row.row;
            for k in 0..m {
                let lambda = basis.eigenvalues[k];
                let coefficient = (0..n).fold(c64::new(0.0, 0.0), |sum, j| {
                    let weight = row.displacement[j]
                        + row.velocity[j] * lambda
                        + row.acceleration[j] * lambda * lambda;
                    sum + weight * basis.shapes[(j, k)]
                }) * basis.weights[k];
                dense[(k, c)] = coefficient.re;
                dense[(m + k, c)] = -coefficient.im;
            }
            // A block's velocity is V R z and its acceleration V R² z (plus
            // the direct terms): the coefficient of z_k takes column k of
            // R and R².
            for block in &basis.blocks {
                let p = block.len();
                let along = |values: &[f64], i: usize| {
                    (0..n).fold(c64::new(0.0, 0.0), |sum, j| {
                        sum + basis.shapes[(j, block.first + i)] * values[j]
                    })
                };
                let position: Vec<c64> = (0..p).map(|i| along(&row.displacement, i)).collect();
                let rate: Vec<c64> = (0..p).map(|i| along(&row.velocity, i)).collect();
                let acceleration: Vec<c64> = (0..p).map(|i| along(&row.acceleration, i)).collect();
                // (velocity shapes)·R, then ·R again for R².
                let times_r = |left: &[c64]| -> Vec<c64> {
                    (0..p)
                        .map(|k| (0..p).fold(c64::new(0.0, 0.0), |sum, i| sum + left[i] * block.entry(i, k)))
                        .collect()
                };
                let rate = times_r(&rate);
                let acceleration = times_r(&times_r(&acceleration));
                for i in 0..p {
                    let k = block.first + i;
                    let coefficient = (position[i] + rate[i] + acceleration[i]) * basis.weights[k];
                    dense[(k, c)] = coefficient.re;
                    dense[(m + k, c)] = -coefficient.im;
                }
            }
            for &(k, coefficient) in &regime_row.relaxation {
                dense[(k, c)] += coefficient;
            }
            for j in 0..p {
                let dot =
                    |coefficients: &[f64]| (0..n).map(|i| coefficients[i] * basis.rigid[(i, j)]).sum::<f64>();
                dense[(2 * m + j, c)] = dot(&row.displacement);
                dense[(2 * m + p + j, c)] = dot(&row.velocity);
            }
            for input in 0..r {
                let direct =
                    |matrix: &Mat<f64>| (0..n).map(|j| row.acceleration[j] * matrix[(j, input)]).sum::<f64>();
                dense[(2 * m + 2 * p + input, c)] = row.input[input] + direct(&basis.mass_input);
                dense[(2 * m + 2 * p + r + input, c)] =
                    row.input_rate[input] + direct(&basis.mass_input_rate);
            }
            // The constant force's direct part of q''.
            let load: f64 = (0..n).map(|j| row.acceleration[j] * basis.mass_load[j]).sum();
            constants.push(row.constant + load);
        }
        let used: Vec<usize> =
            (0..all.len()).filter(|&f| (0..rows.len()).any(|c| dense[(f, c)] != 0.0)).collect();
        OutputMap {
            features: used.iter().map(|&f| all[f]).collect(),
            coefficients: Mat::from_fn(used.len(), rows.len(), |f, c| dense[(used[f], c)]),
            constants,
        }
    }

    /// The channels' values at one state (the tests' reference for the
    /// fast paths).
    #[cfg(test)]
    pub(crate) fn apply(&self, state: &State) -> Vec<f64> {
        let features: Vec<f64> = self
            .features
            .iter()
            .map(|feature| match *feature {
                Feature::Real(k) => state.modal[k].re,
                Feature::Imaginary(k) => state.modal[k].im,
                Feature::Rigid(j) => state.rigid[j],
                Feature::RigidRate(j) => state.rigid_rate[j],
                Feature::Height(r) => state.heights[r],
                Feature::Rate(r) => state.rates[r],
            })
            .collect();
        (0..self.constants.len()).map(|c| self.combine(c, &features)).collect()
    }

    /// Channel c's value from the features' values (in `features`' order).
    pub(crate) fn combine(&self, c: usize, features: &[f64]) -> f64 {
        self.constants[c]
            + features.iter().enumerate().map(|(f, value)| value * self.coefficients[(f, c)]).sum::<f64>()
    }

    /// The modes whose Re z or Im z some channel uses, ascending.
    /// The bytes the map holds (its coefficients, features and constants).
    pub(crate) fn bytes(&self) -> usize {
        8 * self.coefficients.nrows() * self.coefficients.ncols()
            + std::mem::size_of::<Feature>() * self.features.len()
            + 8 * self.constants.len()
    }

    pub(crate) fn modes(&self) -> Vec<usize> {
        let mut modes: Vec<usize> = self
            .features
            .iter()
            .filter_map(|feature| match *feature {
                Feature::Real(k) | Feature::Imaginary(k) => Some(k),
                _ => None,
            })
            .collect();
        modes.sort_unstable();
        modes.dedup();
        modes
    }
}

/// Per channel, its one-channel map in every regime of a trajectory
/// (`[channel][regime]`), for channels evaluated at arbitrary instants:
/// built in one pass over the regimes, so that a record whose evicted
/// bases are built again builds each once, not once per channel.
pub(crate) fn channel_maps(trajectory: &Trajectory<'_>, channels: &[Channel]) -> Vec<Vec<OutputMap>> {
    let mut maps: Vec<Vec<OutputMap>> =
        channels.iter().map(|_| Vec::with_capacity(trajectory.regimes().len())).collect();
    for (index, regime) in trajectory.regimes().iter().enumerate() {
        let basis = trajectory.regime_basis(index);
        for (channel, list) in channels.iter().zip(&mut maps) {
            list.push(OutputMap::new(regime, &basis, trajectory.wheels(), std::slice::from_ref(channel)));
        }
    }
    maps
}
