//! The modal state along a run: exact at every breakpoint of the inputs,
//! and from there exact at any time.
//!
//! Between consecutive breakpoints (the union of every rail signal's knots)
//! every input is linear, so each modal coordinate obeys
//! `z' = λ z + g₀ + g₁ τ` and is
//! `z(τ) = e^{λτ} z(0) + τ φ₁(λτ) g₀ + τ² φ₂(λτ) g₁` (see [`crate::phi`]).
//! At a breakpoint the state is carried over, a jump Δh adds the damper
//! impulse `U' Δh`, and g₀, g₁ restart from the signals' own values there
//! (not accumulated), so rounding does not build up along a long record:
//! each interval adds a few ulps of the state, never a growing phase.

use faer::c64;
use railmodal_model::Signal;
use railmodal_response::{ContactMode, Wheel};

use crate::basis::ModalBasis;
use crate::contact::{BasisRef, ContactEvent, Regime, RegimeBases, RegimeLibrary};
use crate::phi::exp_phi;

/// Which limit of a value that jumps at a breakpoint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The left limit, just before the time.
    Before,
    /// The value at the time, which is the right limit (the inputs are
    /// right-continuous).
    After,
}

/// A time at which to evaluate a response, with the side of a jump.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instant {
    /// t ≥ 0, s.
    pub time: f64,
    /// Which limit where the response jumps.
    pub side: Side,
}

impl Instant {
    /// The value at `time` (just after, where something jumps).
    pub fn at(time: f64) -> Self {
        Instant { time, side: Side::After }
    }

    /// The value just before `time`.
    pub fn before(time: f64) -> Self {
        Instant { time, side: Side::Before }
    }
}

/// Text that is not an [`Instant`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("`{text}` is not a time ≥ 0 in seconds")]
pub struct NotAnInstant {
    /// The text, trimmed.
    pub text: String,
}

/// `T` (the value at T, after any jump) or `T-` (just before T), T a finite
/// number ≥ 0 of seconds, white space around it ignored: the one rule of
/// every front end.
impl std::str::FromStr for Instant {
    type Err = NotAnInstant;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let text = text.trim();
        let (number, side) = match text.strip_suffix('-') {
            Some(number) => (number.trim_end(), Side::Before),
            None => (text, Side::After),
        };
        match number.parse::<f64>() {
            Ok(time) if time.is_finite() && time >= 0.0 => Ok(Instant { time, side }),
            _ => Err(NotAnInstant { text: text.to_owned() }),
        }
    }
}

/// The modal state of one interval's start.
#[derive(Clone, Debug)]
pub(crate) struct Anchor {
    /// The breakpoint or contact event, s.
    pub time: f64,
    /// The contact regime on the interval (index into the trajectory's
    /// regimes).
    pub regime: usize,
    /// z just after it (m).
    pub state: Vec<c64>,
    /// g₀ = U h + U' h' + load just after it (m).
    pub forcing: Vec<c64>,
    /// g₁ = U h' on the interval (m).
    pub forcing_slope: Vec<c64>,
    /// The rigid coordinates p just after it.
    pub rigid: Vec<f64>,
    /// Their rates p'.
    pub rigid_rate: Vec<f64>,
    /// p'' = Φ₀ᵀ (Ke h + Be h' + f) just after it.
    pub rigid_forcing: Vec<f64>,
    /// The third derivative Φ₀ᵀ Ke h' on the interval.
    pub rigid_forcing_slope: Vec<f64>,
    /// h just after it (r).
    pub heights: Vec<f64>,
    /// h' on the interval (r).
    pub rates: Vec<f64>,
}

impl Anchor {
    /// The anchor of a state at `time` with the inputs `heights`, `rates`.
    pub(crate) fn new(
        basis: &ModalBasis,
        regime: usize,
        time: f64,
        state: Vec<c64>,
        (rigid, rigid_rate): (Vec<f64>, Vec<f64>),
        heights: Vec<f64>,
        rates: Vec<f64>,
    ) -> Self {
        let (forcing, forcing_slope) = (0..basis.len())
            .map(|k| {
                let slope = basis.project(&basis.input, k, &rates);
                (
                    basis.project(&basis.input, k, &heights)
                        + basis.project(&basis.input_rate, k, &rates)
                        + basis.load[k],
                    slope,
                )
            })
            .unzip();
        let real = |matrix: &faer::Mat<f64>, j: usize, values: &[f64]| -> f64 {
            values.iter().enumerate().map(|(r, v)| matrix[(j, r)] * v).sum()
        };
        let (rigid_forcing, rigid_forcing_slope) = (0..basis.rigid_len())
            .map(|j| {
                (
                    real(&basis.rigid_input, j, &heights)
                        + real(&basis.rigid_input_rate, j, &rates)
                        + basis.rigid_load[j],
                    real(&basis.rigid_input, j, &rates),
                )
            })
            .unzip();
        Anchor {
            time,
            regime,
            state,
            forcing,
            forcing_slope,
            rigid,
            rigid_rate,
            rigid_forcing,
            rigid_forcing_slope,
            heights,
            rates,
        }
    }

    /// h at τ after the anchor.
    pub(crate) fn heights_at(&self, tau: f64) -> Vec<f64> {
        (0..self.heights.len()).map(|r| self.height_at(r, tau)).collect()
    }

    /// Rail height r at τ after the anchor (the heights are linear between
    /// anchors).
    pub(crate) fn height_at(&self, r: usize, tau: f64) -> f64 {
        self.heights[r] + self.rates[r] * tau
    }
}

/// The modal state along a run from t = 0 to `end`: at every breakpoint of
/// the inputs and, with one-sided contact, at every contact event, in the
/// contact regime that holds from there.
#[derive(Clone, Debug)]
pub struct Trajectory<'a> {
    pub(crate) regimes: Vec<Regime>,
    pub(crate) bases: RegimeBases<'a>,
    pub(crate) anchors: Vec<Anchor>,
    pub(crate) wheels: Vec<Wheel>,
    pub(crate) events: Vec<ContactEvent>,
    pub(crate) contact: ContactMode,
    end: f64,
}

/// The modal state and inputs at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// The contact regime (index into [`Trajectory::regimes`]).
    pub regime: usize,
    /// z (m).
    pub modal: Vec<c64>,
    /// The rigid coordinates p (empty unless some motion is free).
    pub rigid: Vec<f64>,
    /// Their rates p'.
    pub rigid_rate: Vec<f64>,
    /// h (r).
    pub heights: Vec<f64>,
    /// h' (r).
    pub rates: Vec<f64>,
}

/// The breakpoints of `signals` in (0, end], ascending.
pub(crate) fn breakpoints(signals: &[Signal], end: f64) -> Vec<f64> {
    let mut times: Vec<f64> = signals
        .iter()
        .flat_map(|signal| signal.knots().iter().map(|knot| knot.at))
        .filter(|&at| at > 0.0 && at <= end)
        .collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    times
}

/// The heights of every signal at t (the value after a jump).
pub(crate) fn heights_at(signals: &[Signal], t: f64) -> Vec<f64> {
    signals.iter().map(|signal| signal.value(t)).collect()
}

/// The rates of every signal just after t.
pub(crate) fn rates_at(signals: &[Signal], t: f64) -> Vec<f64> {
    signals.iter().map(|signal| signal.slope(t)).collect()
}

impl<'a> Trajectory<'a> {
    /// The run over `signals` (one per rail link, the columns of Ke and Be)
    /// from rest in static equilibrium on the heights at t = 0 to `end`,
    /// every wheel bonded to its rail (the linear model).
    ///
    /// # Panics
    /// If the number of signals is not the number of rail inputs, or `end`
    /// is negative or not finite.
    pub fn new(basis: &'a ModalBasis, signals: &[Signal], end: f64) -> Self {
        Self::linear_with(RegimeBases::bonded(basis), signals, end)
    }

    /// [`Trajectory::new`] on the basis of `library` (every wheel on the
    /// rail), whose sampling tables it shares with every other record on
    /// the library at the same grid step: the same values.
    ///
    /// # Panics
    /// As [`Trajectory::new`].
    pub fn linear_in(library: &'a RegimeLibrary, signals: &[Signal], end: f64) -> Self {
        Self::linear_with(RegimeBases::bonded_in(library), signals, end)
    }

    fn linear_with(bases: RegimeBases<'a>, signals: &[Signal], end: f64) -> Self {
        let basis = bases.bonded_basis();
        assert_eq!(signals.len(), basis.inputs(), "one signal per rail link");
        assert!(end.is_finite() && end >= 0.0, "the run must end at a finite time ≥ 0");
        let times = breakpoints(signals, end);
        let mut anchors = Vec::with_capacity(times.len() + 1);
        let start = heights_at(signals, 0.0);
        let rest = basis.rest(&start);
        anchors.push(Anchor::new(
            basis,
            0,
            0.0,
            rest,
            (Vec::new(), Vec::new()),
            start,
            rates_at(signals, 0.0),
        ));
        for &time in &times {
            let previous = anchors.last().unwrap_or_else(|| unreachable!("the first anchor is pushed above"));
            let mut state = propagate(basis, previous, time - previous.time);
            let jumps: Vec<f64> =
                signals.iter().map(|signal| signal.value(time) - signal.value_before(time)).collect();
            if jumps.iter().any(|&jump| jump != 0.0) {
                for (k, z) in state.iter_mut().enumerate() {
                    *z += basis.project(&basis.input_rate, k, &jumps);
                }
            }
            let (heights, rates) = (heights_at(signals, time), rates_at(signals, time));
            anchors.push(Anchor::new(basis, 0, time, state, (Vec::new(), Vec::new()), heights, rates));
        }
        Trajectory {
            regimes: vec![Regime::bonded(0)],
            bases,
            anchors,
            wheels: Vec::new(),
            events: Vec::new(),
            contact: ContactMode::Linear,
            end,
        }
    }

    /// Assembles a trajectory from its parts (the one-sided construction).
    pub(crate) fn from_parts(
        regimes: Vec<Regime>,
        bases: RegimeBases<'a>,
        anchors: Vec<Anchor>,
        wheels: Vec<Wheel>,
        events: Vec<ContactEvent>,
        end: f64,
    ) -> Self {
        Trajectory { regimes, bases, anchors, wheels, events, contact: ContactMode::OneSided, end }
    }

    /// The modal basis with every wheel on its rail.
    pub fn basis(&self) -> &'a ModalBasis {
        self.bases.bonded_basis()
    }

    /// The contact regimes the run passed through (the first has every
    /// wheel on its rail).
    pub fn regimes(&self) -> &[Regime] {
        &self.regimes
    }

    /// The modal basis of regime `index` (of [`Trajectory::regimes`]), as
    /// evaluation reads it: but for regime 0 (every wheel on the rail, the
    /// basis the run was given), without the parts only entering it needs
    /// (the projection of a state, the inputs' forcing), which are empty. A
    /// record holds at most [`REGIME_BASES_BYTES`](crate::REGIME_BASES_BYTES)
    /// of its regimes' bases and builds an evicted one again when it is
    /// read (the same bits).
    ///
    /// # Panics
    /// If there is no such regime.
    pub fn regime_basis(&self, index: usize) -> BasisRef<'a> {
        assert!(
            index < self.regimes.len(),
            "the record met {} regimes, not {}",
            self.regimes.len(),
            index + 1
        );
        self.bases.get(&self.regimes, index)
    }

    /// Which contact model the run used.
    pub fn contact(&self) -> ContactMode {
        self.contact
    }

    /// The wheels (rail links) of a one-sided run, in input order; empty
    /// for the linear model.
    pub fn wheels(&self) -> &[Wheel] {
        &self.wheels
    }

    /// Every lift-off and touchdown, in time order (none for the linear
    /// model).
    pub fn events(&self) -> &[ContactEvent] {
        &self.events
    }

    /// The breakpoints and contact events in (0, end], ascending: where
    /// some input jumps or changes slope, or a wheel lifts or lands.
    pub fn breakpoints(&self) -> impl Iterator<Item = f64> + '_ {
        self.anchors.iter().skip(1).map(|anchor| anchor.time)
    }

    /// The end of the run.
    pub fn end(&self) -> f64 {
        self.end
    }

    /// The index of the interval an instant falls in.
    pub(crate) fn interval(&self, instant: Instant) -> usize {
        let count = match instant.side {
            Side::After => self.anchors.partition_point(|anchor| anchor.time <= instant.time),
            Side::Before => self.anchors.partition_point(|anchor| anchor.time < instant.time),
        };
        count.saturating_sub(1)
    }

    /// How far, in radians, the record's phases can have drifted from the
    /// exact response's by `until`: each stretch between anchors at the
    /// rate of its own regime's basis ([`ModalBasis::phase_accuracy`],
    /// linear in t), summed, since an error made in one regime is carried
    /// into the next as part of the state. A linear run's is its basis's
    /// `phase_accuracy(until)`. The one rule of both contact modes.
    pub fn phase_accuracy(&self, until: f64) -> f64 {
        let mut total = 0.0;
        for (index, anchor) in self.anchors.iter().enumerate() {
            if anchor.time >= until {
                break;
            }
            let next = self.anchors.get(index + 1).map_or(until, |next| next.time.min(until));
            let basis = self.basis_of(anchor);
            total += basis.phase_drift(next - anchor.time);
            // The state is projected into a basis only on entering its
            // regime (re-anchoring within one evaluates exactly).
            if index == 0 || self.anchors[index - 1].regime != anchor.regime {
                total += basis.amplitude_accuracy();
            }
        }
        total
    }

    /// The basis of an anchor's regime.
    pub(crate) fn basis_of(&self, anchor: &Anchor) -> BasisRef<'a> {
        self.bases.get(&self.regimes, anchor.regime)
    }

    /// The exact modal state and inputs at an instant.
    ///
    /// # Panics
    /// If the time is outside [0, end].
    pub fn state(&self, instant: Instant) -> State {
        let anchor = self.anchor_of(instant);
        state_at(&self.basis_of(anchor), anchor, instant.time - anchor.time)
    }

    /// The anchor an instant's exact state propagates from.
    ///
    /// # Panics
    /// If the time is outside [0, end].
    pub(crate) fn anchor_of(&self, instant: Instant) -> &Anchor {
        assert!(
            (0.0..=self.end).contains(&instant.time),
            "t = {} outside the run [0, {}]",
            instant.time,
            self.end
        );
        &self.anchors[self.interval(instant)]
    }
}

/// The state τ after an anchor.
pub(crate) fn state_at(basis: &ModalBasis, anchor: &Anchor, tau: f64) -> State {
    let (rigid, rigid_rate) = propagate_rigid(anchor, tau);
    State {
        regime: anchor.regime,
        modal: propagate(basis, anchor, tau),
        rigid,
        rigid_rate,
        heights: anchor.heights_at(tau),
        rates: anchor.rates.clone(),
    }
}

/// z at τ after an anchor, by the exact formula.
pub(crate) fn propagate(basis: &ModalBasis, anchor: &Anchor, tau: f64) -> Vec<c64> {
    let mut z = Vec::with_capacity(basis.len());
    propagate_into(basis, anchor, tau, &mut z);
    z
}

/// [`propagate`] into `z` (its old contents replaced): the event search
/// propagates at every step, and allocating each time cost a tenth of it.
pub(crate) fn propagate_into(basis: &ModalBasis, anchor: &Anchor, tau: f64, z: &mut Vec<c64>) {
    z.clear();
    z.extend((0..basis.len()).map(|k| propagate_uncoupled(basis, anchor, tau, k)));
    for block in &basis.blocks {
        let values = block.propagate(&anchor.state, &anchor.forcing, &anchor.forcing_slope, tau);
        z[block.range()].copy_from_slice(&values);
    }
}

/// z_k at τ after an anchor: `e^{λτ} z₀ + τφ₁(λτ) g₀ + τ²φ₂(λτ) g₁`, or
/// its block's matrix form ([`crate::ModeBlock::propagate`]).
pub(crate) fn propagate_mode(basis: &ModalBasis, anchor: &Anchor, tau: f64, k: usize) -> c64 {
    match basis.block_of(k) {
        Some((block, row)) => {
            block.propagate(&anchor.state, &anchor.forcing, &anchor.forcing_slope, tau)[row]
        }
        None => propagate_uncoupled(basis, anchor, tau, k),
    }
}

/// z_k at τ after an anchor as an uncoupled coordinate.
pub(crate) fn propagate_uncoupled(basis: &ModalBasis, anchor: &Anchor, tau: f64, k: usize) -> c64 {
    let x = basis.eigenvalues[k] * tau;
    let (exp, phi1, phi2) = exp_phi(x);
    exp * anchor.state[k] + anchor.forcing[k] * (phi1 * tau) + anchor.forcing_slope[k] * (phi2 * (tau * tau))
}

/// The rigid coordinates and rates at τ after an anchor:
/// `p = p₀ + p₀' τ + f₀ τ²/2 + f₁ τ³/6`, `p' = p₀' + f₀ τ + f₁ τ²/2`.
pub(crate) fn propagate_rigid(anchor: &Anchor, tau: f64) -> (Vec<f64>, Vec<f64>) {
    (0..anchor.rigid.len()).map(|j| propagate_rigid_one(anchor, tau, j)).unzip()
}

/// [`propagate_rigid`] of the rigid coordinate j alone: (p_j, p'_j).
pub(crate) fn propagate_rigid_one(anchor: &Anchor, tau: f64, j: usize) -> (f64, f64) {
    let (half, sixth) = (0.5 * tau * tau, tau * tau * tau / 6.0);
    let (p, rate, f0, f1) =
        (anchor.rigid[j], anchor.rigid_rate[j], anchor.rigid_forcing[j], anchor.rigid_forcing_slope[j]);
    (p + rate * tau + f0 * half + f1 * sixth, rate + f0 * tau + f1 * half)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instants_read_as_every_front_end_writes_them() {
        assert_eq!("11.7".parse(), Ok(Instant::at(11.7)));
        assert_eq!(" 11.7- ".parse(), Ok(Instant::before(11.7)));
        assert_eq!("0".parse(), Ok(Instant::at(0.0)));
        for bad in ["-1", "1e400", "NaN", "inf", "", "-", "t", "1--"] {
            assert_eq!(bad.parse::<Instant>(), Err(NotAnInstant { text: bad.trim().to_owned() }), "{bad:?}");
        }
    }
}
