//! Channels as linear maps of the modal state: every channel is
//! `Σ_k (a_k Re z_k + b_k Im z_k) + Σ_r (c_r h_r + d_r h'_r) + constant`.
//!
//! With `q = Re Σ w v z`, `q' = Re Σ w v λ z` and
//! `q'' = Re Σ w v λ² z + M⁻¹ (Ke h + Be h')`, a channel row
//! (coefficients of q, q', q'', h, h') gives the modal coefficient
//! `c_k = w_k Σ_j (d_j + v_j λ_k + a_j λ_k²) V_jk` and contributes
//! `Re(c_k z_k) = Re c_k Re z_k − Im c_k Im z_k`.

use faer::{Mat, c64};
use railmodal_assembly::Channel;

use crate::basis::ModalBasis;
use crate::trajectory::State;

/// One feature of the modal state and inputs that some channel uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Feature {
    /// Re z_k.
    Real(usize),
    /// Im z_k.
    Imaginary(usize),
    /// h_r.
    Height(usize),
    /// h'_r.
    Rate(usize),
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
    pub(crate) fn new(basis: &ModalBasis, channels: &[Channel]) -> Self {
        let (n, m, r) = (basis.dofs(), basis.len(), basis.inputs());
        let all: Vec<Feature> = (0..m)
            .map(Feature::Real)
            .chain((0..m).map(Feature::Imaginary))
            .chain((0..r).map(Feature::Height))
            .chain((0..r).map(Feature::Rate))
            .collect();
        let mut dense = Mat::<f64>::zeros(all.len(), channels.len());
        for (c, channel) in channels.iter().enumerate() {
            let row = &channel.row;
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
            for input in 0..r {
                let direct =
                    |matrix: &Mat<f64>| (0..n).map(|j| row.acceleration[j] * matrix[(j, input)]).sum::<f64>();
                dense[(2 * m + input, c)] = row.input[input] + direct(&basis.mass_input);
                dense[(2 * m + r + input, c)] = row.input_rate[input] + direct(&basis.mass_input_rate);
            }
        }
        let used: Vec<usize> =
            (0..all.len()).filter(|&f| (0..channels.len()).any(|c| dense[(f, c)] != 0.0)).collect();
        OutputMap {
            features: used.iter().map(|&f| all[f]).collect(),
            coefficients: Mat::from_fn(used.len(), channels.len(), |f, c| dense[(used[f], c)]),
            constants: channels.iter().map(|channel| channel.row.constant).collect(),
        }
    }

    /// The channels' values at one state.
    pub(crate) fn apply(&self, state: &State) -> Vec<f64> {
        let features: Vec<f64> = self
            .features
            .iter()
            .map(|feature| match *feature {
                Feature::Real(k) => state.modal[k].re,
                Feature::Imaginary(k) => state.modal[k].im,
                Feature::Height(r) => state.heights[r],
                Feature::Rate(r) => state.rates[r],
            })
            .collect();
        (0..self.constants.len())
            .map(|c| {
                self.constants[c]
                    + features
                        .iter()
                        .enumerate()
                        .map(|(f, value)| value * self.coefficients[(f, c)])
                        .sum::<f64>()
            })
            .collect()
    }
}
