//! Frequency response: the Laplace transfer function at p = iω from rail
//! inputs to one output.
//!
//! Every rail link r sees the height `h_r(t) = Re(w_r e^{iωt})` with a
//! complex weight `w_r`; the steady response of a channel
//! `y = c_q q + c_v q' + c_a q'' + c_h h + c_h' h'` is `Re(H e^{iωt})` with
//!
//! ```text
//! Q = (K − ω² M + iω B)⁻¹ (Ke + iω Be) w
//! H = (c_q + iω c_v − ω² c_a) · Q + (c_h + iω c_h') · w
//! ```
//!
//! (a damper's rate input is `h' = iω h`; a channel's constant, a link's
//! static preload, is not part of the response). One rail link's input is
//! the unit weight on its column ([`frequency_response`]); a harmonic track
//! profile at a speed weighs every rail link by its rail and its delay
//! ([`Track`], [`track_weights`], [`track_frequency_response`]).

use faer::{Mat, c64};
use railmodal_assembly::{OutputRow, System};
use railmodal_model::{Model, Rail};
use railmodal_response::ChannelRow;

/// The complex frequency response at each of `omegas` (rad/s) from input
/// column `input` (an index into [`System::inputs`]) to the output
/// `y = dofs · q + inputs · h`: [`weighted_frequency_response`] with the
/// unit weight on `input`.
///
/// # Panics
/// If `input` is out of range or the output row has the wrong length.
pub fn frequency_response(
    system: &System,
    input: usize,
    output: &OutputRow<f64>,
    omegas: &[f64],
) -> Vec<c64> {
    let n = system.len();
    assert_eq!(output.dofs.len(), n, "output row length");
    let row = ChannelRow {
        displacement: output.dofs.clone(),
        input: output.inputs.clone(),
        ..channel_zero(system)
    };
    let weights = unit_weight(system, input);
    weighted_frequency_response(system, &row, omegas, |_| weights.clone())
}

/// The weights of one rail link's height as the only input: 1 on column
/// `input` (an index into [`System::inputs`]), 0 elsewhere.
///
/// # Panics
/// If `input` is out of range.
pub fn unit_weight(system: &System, input: usize) -> Vec<c64> {
    assert!(input < system.inputs.len(), "input {input} out of range");
    let mut weights = vec![c64::new(0.0, 0.0); system.inputs.len()];
    weights[input] = c64::new(1.0, 0.0);
    weights
}

fn channel_zero(system: &System) -> ChannelRow {
    ChannelRow::zero(system.len(), system.inputs.len())
}

/// The complex frequency response of the channel `output` at each of
/// `omegas` (rad/s) when rail link r sees `h_r = Re(w_r e^{iωt})`, the
/// weights `w = weights(ω)` (one per [`System::inputs`], in its order).
/// The channel's constant (a link force's static preload) is left out: H is
/// the dynamic part.
///
/// # Panics
/// If the row or a weight vector has the wrong length.
pub fn weighted_frequency_response(
    system: &System,
    output: &ChannelRow,
    omegas: &[f64],
    mut weights: impl FnMut(f64) -> Vec<c64>,
) -> Vec<c64> {
    let (n, r) = (system.len(), system.inputs.len());
    for (coefficients, length, what) in [
        (&output.displacement, n, "displacement"),
        (&output.velocity, n, "velocity"),
        (&output.acceleration, n, "acceleration"),
        (&output.input, r, "input"),
        (&output.input_rate, r, "input rate"),
        (&output.input_acceleration, r, "input acceleration"),
    ] {
        assert_eq!(coefficients.len(), length, "output row's {what} coefficients");
    }
    omegas
        .iter()
        .map(|&omega| {
            let w = weights(omega);
            assert_eq!(w.len(), r, "one weight per rail input");
            let i_omega = c64::new(0.0, omega);
            let dynamic = Mat::from_fn(n, n, |i, j| {
                c64::new(
                    system.stiffness[(i, j)] - omega * omega * system.mass[(i, j)],
                    omega * system.damping[(i, j)],
                )
            });
            let force = Mat::from_fn(n, 1, |i, _| {
                (0..r)
                    .map(|c| {
                        (c64::new(system.input_stiffness[(i, c)], 0.0)
                            + i_omega * system.input_damping[(i, c)])
                            * w[c]
                    })
                    .sum::<c64>()
            });
            let response = faer::linalg::solvers::Solve::solve(&dynamic.partial_piv_lu(), &force);
            let mut value = c64::new(0.0, 0.0);
            for c in 0..r {
                let coefficient =
                    c64::new(output.input[c] - omega * omega * output.input_acceleration[c], 0.0)
                        + i_omega * output.input_rate[c];
                value += coefficient * w[c];
            }
            for i in 0..n {
                let coefficient = c64::new(
                    output.displacement[i] - omega * omega * output.acceleration[i],
                    omega * output.velocity[i],
                );
                value += coefficient * response[(i, 0)];
            }
            value
        })
        .collect()
}

/// Which rails carry a harmonic track profile, and with which sign.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Track {
    /// Both rails the same profile (vertical irregularity).
    InPhase,
    /// The left rail the profile, the right rail its negative (cross level).
    Antiphase,
    /// The left rail only; the right rail level.
    Left,
    /// The right rail only; the left rail level.
    Right,
}

impl Track {
    /// Every track input.
    pub const ALL: [Track; 4] = [Track::InPhase, Track::Antiphase, Track::Left, Track::Right];

    /// `in-phase`, `antiphase`, `left` or `right`, as on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Track::InPhase => "in-phase",
            Track::Antiphase => "antiphase",
            Track::Left => "left",
            Track::Right => "right",
        }
    }

    /// What the input is, in a phrase (a front end's help for its name).
    pub fn description(self) -> &'static str {
        match self {
            Track::InPhase => "Both rails the same profile",
            Track::Antiphase => "The left rail the profile, the right rail its negative",
            Track::Left => "The left rail only",
            Track::Right => "The right rail only",
        }
    }

    /// The profile's factor on `rail`: 1, −1 or 0.
    pub fn factor(self, rail: Rail) -> f64 {
        match (self, rail) {
            (Track::InPhase | Track::Antiphase | Track::Left, Rail::Left) => 1.0,
            (Track::InPhase | Track::Right, Rail::Right) => 1.0,
            (Track::Antiphase, Rail::Right) => -1.0,
            (Track::Left, Rail::Right) => 0.0,
            (Track::Right, Rail::Left) => 0.0,
        }
    }
}

impl std::str::FromStr for Track {
    type Err = railmodal_model::UnknownChoice;

    /// `in-phase`, `antiphase`, `left` or `right` ([`Track::as_str`]).
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        railmodal_model::parse_choice(text, &Track::ALL, Track::as_str)
    }
}

/// The rail inputs of a harmonic track profile at angular frequency
/// `omega` (rad/s) under a vehicle at `speed` (m/s, > 0), one weight per
/// rail link in [`Model::rail_links`] order (the columns of Ke and Be).
///
/// The rail's profile is `h(s) = Re(e^{iks})`, k = ω/V (wavelength V/f),
/// phased so that the track under the vehicle origin (plan x = 0) is
/// `Re(e^{iωt})`. A link at plan x sees the track at `s = start + V t + x`,
/// ahead of the origin by x/V in time: its weight is
/// `factor(rail) · e^{iωx/V}`.
///
/// # Panics
/// If `speed` is not positive and finite.
pub fn track_weights(model: &Model, track: Track, speed: f64, omega: f64) -> Vec<c64> {
    assert!(speed.is_finite() && speed > 0.0, "the speed must be positive, not {speed}");
    model
        .rail_links()
        .into_iter()
        .map(|index| {
            let link = &model.links[index];
            let rail = link.rail().unwrap_or_else(|| unreachable!("rail_links lists rail links only"));
            let (sin, cos) = (omega * link.at[0].value / speed).sin_cos();
            c64::new(cos, sin) * track.factor(rail)
        })
        .collect()
}

/// The frequency response of the channel `output` to a harmonic track
/// profile under every rail link ([`track_weights`]) at each of `omegas`
/// (rad/s), for `system` assembled from `model`; phase relative to the
/// track height under the vehicle origin.
///
/// # Panics
/// If `speed` is not positive and finite, or the row has the wrong length.
pub fn track_frequency_response(
    model: &Model,
    system: &System,
    track: Track,
    speed: f64,
    output: &ChannelRow,
    omegas: &[f64],
) -> Vec<c64> {
    assert_eq!(model.inputs.len(), system.inputs.len(), "the system is the model's");
    weighted_frequency_response(system, output, omegas, |omega| track_weights(model, track, speed, omega))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_track_factors_are_the_rails_signs() {
        let factors: Vec<(f64, f64)> =
            Track::ALL.iter().map(|t| (t.factor(Rail::Left), t.factor(Rail::Right))).collect();
        assert_eq!(factors, [(1.0, 1.0), (1.0, -1.0), (1.0, 0.0), (0.0, 1.0)]);
        let names: Vec<&str> = Track::ALL.iter().map(|t| t.as_str()).collect();
        assert_eq!(names, ["in-phase", "antiphase", "left", "right"]);
    }
}
