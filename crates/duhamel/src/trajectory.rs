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

use crate::basis::ModalBasis;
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

/// The modal state of one interval's start.
#[derive(Clone, Debug)]
pub(crate) struct Anchor {
    /// The breakpoint, s.
    pub time: f64,
    /// z just after it (m).
    pub state: Vec<c64>,
    /// g₀ = U h + U' h' just after it (m).
    pub forcing: Vec<c64>,
    /// g₁ = U h' on the interval (m).
    pub forcing_slope: Vec<c64>,
    /// h just after it (r).
    pub heights: Vec<f64>,
    /// h' on the interval (r).
    pub rates: Vec<f64>,
}

/// The modal state at every breakpoint of a run from t = 0 to `end`.
#[derive(Clone, Debug)]
pub struct Trajectory<'a> {
    pub(crate) basis: &'a ModalBasis,
    pub(crate) anchors: Vec<Anchor>,
    end: f64,
}

/// The modal state and inputs at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// z (m).
    pub modal: Vec<c64>,
    /// h (r).
    pub heights: Vec<f64>,
    /// h' (r).
    pub rates: Vec<f64>,
}

impl<'a> Trajectory<'a> {
    /// The run over `signals` (one per rail link, the columns of Ke and Be)
    /// from rest in static equilibrium on the heights at t = 0 to `end`.
    ///
    /// # Panics
    /// If the number of signals is not the number of rail inputs, or `end`
    /// is negative or not finite.
    pub fn new(basis: &'a ModalBasis, signals: &[Signal], end: f64) -> Self {
        assert_eq!(signals.len(), basis.inputs(), "one signal per rail link");
        assert!(end.is_finite() && end >= 0.0, "the run must end at a finite time ≥ 0");
        let mut times: Vec<f64> = signals
            .iter()
            .flat_map(|signal| signal.knots().iter().map(|knot| knot.at))
            .filter(|&at| at > 0.0 && at <= end)
            .collect();
        times.sort_by(f64::total_cmp);
        times.dedup();

        let heights_at = |t: f64| signals.iter().map(|signal| signal.value(t)).collect::<Vec<f64>>();
        let rates_at = |t: f64| signals.iter().map(|signal| signal.slope(t)).collect::<Vec<f64>>();
        let anchor = |time: f64, state: Vec<c64>| {
            let heights = heights_at(time);
            let rates = rates_at(time);
            let (forcing, forcing_slope) = (0..basis.len())
                .map(|k| {
                    let slope = basis.project(&basis.input, k, &rates);
                    (
                        basis.project(&basis.input, k, &heights)
                            + basis.project(&basis.input_rate, k, &rates),
                        slope,
                    )
                })
                .unzip();
            Anchor { time, state, forcing, forcing_slope, heights, rates }
        };

        let mut anchors = Vec::with_capacity(times.len() + 1);
        anchors.push(anchor(0.0, basis.rest(&heights_at(0.0))));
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
            anchors.push(anchor(time, state));
        }
        Trajectory { basis, anchors, end }
    }

    /// The modal basis.
    pub fn basis(&self) -> &ModalBasis {
        self.basis
    }

    /// The breakpoints in (0, end], ascending: where some input jumps or
    /// changes slope.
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

    /// The exact modal state and inputs at an instant.
    ///
    /// # Panics
    /// If the time is outside [0, end].
    pub fn state(&self, instant: Instant) -> State {
        assert!(
            (0.0..=self.end).contains(&instant.time),
            "t = {} outside the run [0, {}]",
            instant.time,
            self.end
        );
        let anchor = &self.anchors[self.interval(instant)];
        let tau = instant.time - anchor.time;
        State {
            modal: propagate(self.basis, anchor, tau),
            heights: anchor.heights.iter().zip(&anchor.rates).map(|(h, rate)| h + rate * tau).collect(),
            rates: anchor.rates.clone(),
        }
    }
}

/// z at τ after an anchor, by the exact formula.
pub(crate) fn propagate(basis: &ModalBasis, anchor: &Anchor, tau: f64) -> Vec<c64> {
    (0..basis.len())
        .map(|k| {
            let x = basis.eigenvalues[k] * tau;
            let (exp, phi1, phi2) = exp_phi(x);
            exp * anchor.state[k]
                + anchor.forcing[k] * (phi1 * tau)
                + anchor.forcing_slope[k] * (phi2 * (tau * tau))
        })
        .collect()
}
