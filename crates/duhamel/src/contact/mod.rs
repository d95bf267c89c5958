//! One-sided wheel–rail contact: the exact response of the piecewise-linear
//! vehicle whose wheels can lift off the rail and land again.
//!
//! Between two events the set of wheels on the rail is fixed and the
//! vehicle is linear — a [`Regime`]: the flying wheels' links carry no
//! force, so their stiffness, damping and rail inputs leave the equations,
//! and the static preload they carried becomes a constant force
//! `f = −Σ N₀ a` (the weight they no longer hold). Each regime gets its own
//! [`ModalBasis`] (built when the run first enters it), with rigid
//! coordinates where nothing holds a motion (the vehicle in the air) and,
//! for every flying damped link, one more real coordinate: the relaxing
//! part `d = δ − N₀/k` of its spring's deflection, `d' = −(k/b) d`.
//!
//! A wheel's event function is exact in closed form: its force
//! `N = N₀ − k(a·q − h) − b(a·q' − h')` while on the rail (lift-off when it
//! falls through zero), its rise `a·q − h − N₀/k − d` in flight (touchdown
//! when that falls through zero). Events are found by marching with steps
//! that are safe by construction: from the exact value and derivatives of
//! each function at the current time and a rigorous bound on a higher
//! derivative over the rest of the interval (each modal term's derivative
//! is `z''(τ) e^{λ(t−τ)}`, so `|f''| ≤ Σ |c_k| |z_k''| e^{max(Re λ, 0)Δ}`
//! plus the polynomial terms), the step to the first root of the Taylor
//! lower bound `f + f' s − C s²/2` (or its cubic analogue) cannot pass a
//! zero. The march converges to the first root from the left; near it a
//! probe decides between a crossing (bisection then locates it to the
//! resolution of f64 time) and a touch. No event is missed, whatever the
//! output grid; a dip below zero shorter than [`PROBE`] (10⁻¹² s) is the
//! only thing the search may pass over, and its depth is rounding.
//!
//! At a jump of a rail height the rules are those of a massless wheel: a
//! damped wheel on the rail whose rail drops cannot follow (a damper cannot
//! pull) and flies; a rail rising under a damped wheel on the rail, or into
//! a flying damped wheel, passes the compressive impulse `b·Δ` (the
//! overlap) as in the linear model; an undamped wheel takes no impulse, and
//! lifts at once if its force after the jump is negative. The state is
//! otherwise continuous at every switch (positions and velocities), and is
//! re-expressed in the new regime's basis.

use faer::c64;
use railmodal_assembly::System;
use railmodal_model::Signal;
use railmodal_response::{ChannelRow, Measure, Wheel};

use crate::basis::ModalBasis;
use crate::error::DuhamelError;
use crate::map::RegimeRow;
use crate::trajectory::{
    Anchor, Trajectory, breakpoints, heights_at, propagate, propagate_rigid, rates_at, state_at,
};

mod bases;
mod events;
mod regimes;

pub(crate) use bases::RegimeBases;
use bases::RegimeBuilder;
pub use bases::{BasisRef, RegimeLibrary};
use events::NOISE;
use regimes::Regimes;

/// The shortest dip of an event function below zero the search resolves,
/// s (at times below 10⁴ s; beyond, 8 ulps of the time).
pub const PROBE: f64 = 1e-12;

/// The most contact events one run may have before it is declared
/// chattering.
pub const MAX_EVENTS: usize = 1_000_000;

/// A set of wheels on the rail, whose linear equations hold while it
/// lasts. Its modal basis is [`Trajectory::regime_basis`] (its last
/// coordinates are the flying damped wheels' relaxing deflections).
#[derive(Clone, Debug)]
pub struct Regime {
    /// Per wheel (input order): whether it is off the rail.
    pub flying: Vec<bool>,
    /// Per wheel: the modal coordinate holding its relaxing deflection d
    /// (flying damped wheels only).
    pub relaxation: Vec<Option<usize>>,
}

impl Regime {
    /// Every wheel on the rail.
    pub(crate) fn bonded(wheels: usize) -> Self {
        Regime { flying: vec![false; wheels], relaxation: vec![None; wheels] }
    }

    /// The row of a flying wheel's force, deflection or rise.
    pub(crate) fn flying_row(
        &self,
        wheels: &[Wheel],
        wheel: usize,
        measure: Measure,
        inputs: usize,
    ) -> RegimeRow {
        let spec = &wheels[wheel];
        let mut row = ChannelRow::zero(spec.row.len(), inputs);
        let free = spec.free_deflection();
        let relax = |coefficient: f64| self.relaxation[wheel].map(|k| (k, coefficient)).into_iter().collect();
        match measure {
            Measure::Deflection => {
                row.constant = free;
                RegimeRow { row, relaxation: relax(1.0) }
            }
            Measure::Rise => {
                row.displacement.clone_from(&spec.row);
                row.input[spec.input] = -1.0;
                row.constant = -free;
                RegimeRow { row, relaxation: relax(-1.0) }
            }
            _ => RegimeRow { row, relaxation: Vec::new() },
        }
    }
}

/// What happened to a wheel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactEventKind {
    /// The wheel's force fell to zero (or a rail dropped away under it):
    /// it leaves the rail.
    LiftOff,
    /// Its rise fell to zero (or the rail rose into it): it is back on the
    /// rail.
    Touchdown,
}

/// One switch of one wheel's contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactEvent {
    /// When, s.
    pub time: f64,
    /// The wheel, by index into [`Trajectory::wheels`].
    pub wheel: usize,
    /// Lift-off or touchdown.
    pub kind: ContactEventKind,
    /// Whether it happened at a jump of a rail height.
    pub at_jump: bool,
}

impl<'a> Trajectory<'a> {
    /// The run over `signals` with one-sided wheel–rail contact: every
    /// wheel (`wheels`, in input order, from
    /// [`railmodal_response::wheels`]) lifts when its force reaches zero
    /// and lands when its rise does. `basis` is the system's own (every
    /// wheel on the rail); a run on which no wheel lifts is then the linear
    /// one, value for value.
    ///
    /// # Errors
    /// A regime's basis that cannot be built (a damped free motion, a
    /// defective damped regime), a wheel in tension at t = 0, or chattering
    /// contact.
    ///
    /// # Panics
    /// If the numbers of signals, wheels and rail inputs differ, or `end`
    /// is negative or not finite.
    pub fn one_sided(
        basis: &'a ModalBasis,
        system: &System,
        wheels: &[Wheel],
        signals: &[Signal],
        end: f64,
    ) -> Result<Self, DuhamelError> {
        assert_eq!(wheels.len(), basis.inputs(), "one wheel per rail link");
        Self::one_sided_with(basis, RegimeBuilder::new(system, wheels), signals, end)
    }

    /// [`Trajectory::one_sided`] on the system and wheels of `library`,
    /// whose bases of the contact regimes it meets are built once for
    /// every run on it (the same values as a run of its own).
    ///
    /// # Errors
    /// As [`Trajectory::one_sided`].
    ///
    /// # Panics
    /// If the numbers of signals and rail inputs differ, or `end` is
    /// negative or not finite.
    pub fn one_sided_in(
        library: &'a RegimeLibrary,
        signals: &[Signal],
        end: f64,
    ) -> Result<Self, DuhamelError> {
        Self::one_sided_with(library.basis(), library.builder(), signals, end)
    }

    fn one_sided_with(
        basis: &'a ModalBasis,
        builder: RegimeBuilder,
        signals: &[Signal],
        end: f64,
    ) -> Result<Self, DuhamelError> {
        assert_eq!(signals.len(), basis.inputs(), "one signal per rail link");
        assert!(end.is_finite() && end >= 0.0, "the run must end at a finite time ≥ 0");
        let times = breakpoints(signals, end);
        let wheels = &builder.wheels().to_vec();
        let mut regimes = Regimes::new(basis, builder);
        let start = heights_at(signals, 0.0);
        let rest = basis.rest(&start);
        let (q, _) = basis.physical(&rest, &[], &[]);
        // Tension is judged against the rounding of the static solve, whose
        // scale is the weight the rails carry (every wheel's static force),
        // and of the deflection's terms. Regression: a wheel whose static
        // load is exactly zero, rounded to −5·10⁻¹³ N, was refused on level
        // track.
        let weight: f64 = wheels.iter().map(|wheel| wheel.static_force.abs()).sum();
        for wheel in wheels {
            let force =
                wheel.static_force - wheel.stiffness * wheel.contact_deflection(&q, start[wheel.input]);
            let terms: f64 =
                wheel.row.iter().zip(&q).map(|(a, q)| (a * q).abs()).sum::<f64>() + start[wheel.input].abs();
            if force < -NOISE * (weight + wheel.stiffness * terms) {
                return Err(DuhamelError::TensileStart { wheel: wheel.name.clone(), force });
            }
        }
        let mut anchors =
            vec![Anchor::new(basis, 0, 0.0, rest, (Vec::new(), Vec::new()), start, rates_at(signals, 0.0))];
        let mut events: Vec<ContactEvent> = Vec::new();
        let mut fresh: Vec<usize> = Vec::new();
        let mut next = 0;
        // The last breakpoint at which a rail jumped: a wheel that switches
        // there switches because of the jump.
        let mut last_jump = f64::NAN;
        loop {
            let anchor = anchors.last().unwrap_or_else(|| unreachable!("the first anchor is pushed above"));
            let until = times.get(next).copied().unwrap_or(end);
            let regime = anchor.regime;
            let found = regimes.march(regime, anchor, until, &fresh)?;
            let (time, flying, mut physical, switched, at_jump, heights, rates) = match found {
                Some((time, ref switching)) => {
                    let physical = Physical::at(&regimes.list[regime], regimes.basis(regime), anchor, time);
                    let mut flying = regimes.list[regime].flying.clone();
                    for &wheel in switching {
                        flying[wheel] = !flying[wheel];
                    }
                    let heights = anchor.heights_at(time - anchor.time);
                    (
                        time,
                        flying,
                        physical,
                        switching.clone(),
                        time == last_jump,
                        heights,
                        anchor.rates.clone(),
                    )
                }
                None if next < times.len() => {
                    next += 1;
                    let time = until;
                    let mut physical =
                        Physical::at(&regimes.list[regime], regimes.basis(regime), anchor, time);
                    let before = anchor.heights_at(time - anchor.time);
                    let mut flying = regimes.list[regime].flying.clone();
                    let mut switched = Vec::new();
                    for (w, wheel) in wheels.iter().enumerate() {
                        let jump = signals[w].value(time) - signals[w].value_before(time);
                        if jump == 0.0 {
                            continue;
                        }
                        last_jump = time;
                        if !flying[w] {
                            if wheel.is_damped() && jump < 0.0 {
                                // The damper cannot pull: the wheel stays where it was.
                                physical.relaxing[w] = wheel.contact_deflection(&physical.q, before[w])
                                    - wheel.free_deflection();
                                flying[w] = true;
                                switched.push(w);
                            } else if wheel.is_damped() {
                                physical.impulse(basis, w, jump);
                            }
                        } else {
                            let rise = physical.rise(wheel, w, before[w]) - jump;
                            if rise < 0.0 {
                                if wheel.is_damped() {
                                    physical.impulse(basis, w, -rise);
                                }
                                flying[w] = false;
                                switched.push(w);
                            }
                        }
                    }
                    (
                        time,
                        flying,
                        physical,
                        switched,
                        true,
                        heights_at(signals, time),
                        rates_at(signals, time),
                    )
                }
                None => break,
            };
            for &w in &switched {
                let kind = if flying[w] { ContactEventKind::LiftOff } else { ContactEventKind::Touchdown };
                if kind == ContactEventKind::LiftOff && found.is_some() && wheels[w].is_damped() {
                    physical.relaxing[w] =
                        wheels[w].contact_deflection(&physical.q, heights[w]) - wheels[w].free_deflection();
                }
                events.push(ContactEvent { time, wheel: w, kind, at_jump });
            }
            // At every doubling of the count past 4096, the rate so far
            // tells whether the whole record fits: ordinary bouncing that
            // would pass the limit is refused early, with its rate, rather
            // than called chattering when the limit is reached. Regression:
            // 28 events/s over 10⁵ s ran 50 s, then said "chattering".
            if events.len() >= 4096 && events.len().is_power_of_two() && time > 0.0 {
                let rate = events.len() as f64 / time;
                let projected = rate * end;
                if projected > MAX_EVENTS as f64 {
                    return Err(DuhamelError::TooManyEvents { rate, end, projected, limit: MAX_EVENTS });
                }
            }
            if events.len() > MAX_EVENTS {
                return Err(DuhamelError::Chattering { what: "more than a million contact events", time });
            }
            let index = regimes.switch(regime, &flying)?;
            let (target, target_basis) = (&regimes.list[index], regimes.basis(index));
            let (modal, rigid) = if index == regime {
                // The same regime across a breakpoint: carried as the linear
                // trajectory carries it (the impulse U' Δh in modal
                // coordinates), so that a run on which nothing lifts is the
                // linear run, value for value.
                carry(target_basis, anchor, time, signals)
            } else {
                let (mut modal, rigid, rigid_rate) =
                    target_basis.coordinates(&physical.q, &physical.velocity);
                for (w, slot) in target.relaxation.iter().enumerate() {
                    if let Some(k) = *slot {
                        modal[k] = c64::new(physical.relaxing[w], 0.0);
                    }
                }
                (modal, (rigid, rigid_rate))
            };
            let anchor = Anchor::new(target_basis, index, time, modal, rigid, heights, rates);
            let previous_time = anchors.last().map_or(f64::NAN, |last| last.time);
            let from_march = found.is_some();
            if previous_time == time && from_march {
                // A second switch at the same instant replaces the anchor.
                fresh.extend(switched);
                if fresh.len() > 4 * wheels.len() + 4 {
                    return Err(DuhamelError::Chattering { what: "the contact cannot be decided", time });
                }
                anchors.pop();
            } else if from_march {
                fresh = switched;
            } else {
                // Wheels switched by a jump's rules are tested at once: a
                // damper's impulse can throw a landing wheel off again.
                fresh = Vec::new();
            }
            anchors.push(anchor);
        }
        let (list, bases) = regimes.finish();
        Ok(Trajectory::from_parts(list, bases, anchors, wheels.to_vec(), events, end))
    }
}

/// The state at a breakpoint carried within one regime: propagated to
/// it, plus the damper impulse `U' Δh` of the jumps there (the rigid rates
/// take `Φ₀ᵀ Be Δh`).
fn carry(
    basis: &ModalBasis,
    anchor: &Anchor,
    time: f64,
    signals: &[Signal],
) -> (Vec<c64>, (Vec<f64>, Vec<f64>)) {
    let tau = time - anchor.time;
    let mut modal = propagate(basis, anchor, tau);
    let (rigid, mut rigid_rate) = propagate_rigid(anchor, tau);
    let jumps: Vec<f64> =
        signals.iter().map(|signal| signal.value(time) - signal.value_before(time)).collect();
    if jumps.iter().any(|&jump| jump != 0.0) {
        for (k, z) in modal.iter_mut().enumerate() {
            *z += basis.project(&basis.input_rate, k, &jumps);
        }
        for (j, rate) in rigid_rate.iter_mut().enumerate() {
            *rate +=
                jumps.iter().enumerate().map(|(r, jump)| basis.rigid_input_rate[(j, r)] * jump).sum::<f64>();
        }
    }
    (modal, (rigid, rigid_rate))
}

/// The physical state at one instant: q, q', and each flying damped
/// wheel's relaxing deflection d.
struct Physical {
    q: Vec<f64>,
    velocity: Vec<f64>,
    relaxing: Vec<f64>,
}

impl Physical {
    fn at(regime: &Regime, basis: &ModalBasis, anchor: &Anchor, time: f64) -> Self {
        let state = state_at(basis, anchor, time - anchor.time);
        let (q, velocity) = basis.physical(&state.modal, &state.rigid, &state.rigid_rate);
        let relaxing = regime.relaxation.iter().map(|slot| slot.map_or(0.0, |k| state.modal[k].re)).collect();
        Physical { q, velocity, relaxing }
    }

    /// A flying wheel's rise above a rail at `height`.
    fn rise(&self, wheel: &Wheel, w: usize, height: f64) -> f64 {
        wheel.contact_deflection(&self.q, height) - wheel.free_deflection() - self.relaxing[w]
    }

    /// The damper impulse of wheel w compressed by `amount` at once: q' jumps
    /// by `M⁻¹ b a · amount` (the column of M⁻¹ Be).
    fn impulse(&mut self, basis: &ModalBasis, w: usize, amount: f64) {
        for i in 0..self.velocity.len() {
            self.velocity[i] += basis.mass_input_rate[(i, w)] * amount;
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::cache::TEST_BASES_BUDGET;
    use crate::evaluate::Grid;
    use crate::test_case::Case;
    use crate::trajectory::Trajectory;

    /// The regimes' bases are held to their budget, the least recently
    /// used evicted and built again when the record comes back to it: with
    /// room for three bases, the undamped wagon over B-III (27 regimes in
    /// 30 s, many re-entered) has the same events and states, bit for bit,
    /// and its bases read after the run are the ones it built.
    #[test]
    fn regime_bases_past_their_budget_are_evicted_and_built_again() {
        let case = Case::new("wagon-B", "wedges-III");
        let end = case.scenario.duration;
        let run = || Trajectory::one_sided(&case.basis, &case.system, &case.wheels, &case.signals(), end);
        let whole = run().expect("the record");
        assert_eq!(whole.regimes().len(), 27);
        let one = whole.regime_basis(1).kept_bytes();
        TEST_BASES_BUDGET.with(|budget| budget.set(Some(3 * one)));
        let evicting = run();
        TEST_BASES_BUDGET.with(|budget| budget.set(None));
        let evicting = evicting.expect("a record past the budget is answered");
        assert_eq!(evicting.events(), whole.events());
        assert_eq!(evicting.anchors.len(), whole.anchors.len());
        for (a, b) in evicting.anchors.iter().zip(&whole.anchors) {
            assert_eq!((a.time.to_bits(), a.regime), (b.time.to_bits(), b.regime));
            assert!(a.state.iter().zip(&b.state).all(|(x, y)| x == y), "the state at {}", a.time);
        }
        let built_during_run = evicting.bases.rebuilt();
        for index in (1..27).rev() {
            let (rebuilt, kept) = (evicting.regime_basis(index), whole.regime_basis(index));
            assert_eq!(rebuilt.eigenvalues, kept.eigenvalues, "regime {index}");
            assert_eq!(rebuilt.shapes, kept.shapes, "regime {index}");
            assert_eq!(rebuilt.projection.nrows(), 0, "a kept basis has no entry parts");
        }
        assert!(evicting.bases.rebuilt() > built_during_run, "the bases read after the run were rebuilt");
    }

    /// Runs of one library (the damped wagon over two wedge cases, as a
    /// study of scenario factors runs it) are the runs of their own, bit
    /// for bit, and the second finds the regimes the first built.
    #[test]
    fn runs_of_a_regime_library_are_their_own_runs() {
        let first = Case::new("wagon-B-damped", "wedges-III");
        let second = Case::new("wagon-B-damped", "wedges-IV");
        let library = super::RegimeLibrary::new(first.basis.clone(), &first.system, &first.wheels);
        let same = |a: &Trajectory<'_>, b: &Trajectory<'_>| {
            assert_eq!(a.events(), b.events());
            assert_eq!(a.anchors.len(), b.anchors.len());
            for (a, b) in a.anchors.iter().zip(&b.anchors) {
                assert_eq!((a.time.to_bits(), a.regime), (b.time.to_bits(), b.regime));
                assert!(a.state.iter().zip(&b.state).all(|(x, y)| x == y), "the state at {}", a.time);
            }
        };
        for (round, case) in [&first, &second, &first].into_iter().enumerate() {
            let end = case.scenario.duration;
            let own = Trajectory::one_sided(&case.basis, &case.system, &case.wheels, &case.signals(), end)
                .expect("the record");
            let held = library.held();
            let shared = Trajectory::one_sided_in(&library, &case.signals(), end).expect("the record");
            same(&shared, &own);
            // Every regime but the bonded one is in the library after a run
            // (none is new to it on the third).
            assert!(library.held() >= own.regimes().len() - 1, "round {round}");
            if round == 2 {
                assert_eq!(library.held(), held, "the third run built nothing");
            }
            for index in 1..own.regimes().len() {
                assert_eq!(shared.regime_basis(index).eigenvalues, own.regime_basis(index).eigenvalues);
            }
        }
    }

    /// The samples of records on a library, whose sampling tables they
    /// share, are those of records of their own, bit for bit: one-sided
    /// and linear, two scenarios, a grid whose blocks are short first (its
    /// tables are replaced by longer ones) and a second step.
    #[test]
    fn samples_on_a_regime_library_are_those_of_their_own_runs() {
        let first = Case::new("wagon-B-damped", "wedges-III");
        let second = Case::new("wagon-B-damped", "wedges-IV");
        let library = super::RegimeLibrary::new(first.basis.clone(), &first.system, &first.wheels);
        let bits = |response: &railmodal_response::Response| {
            let values = &response.values;
            (0..values.ncols())
                .flat_map(|c| (0..values.nrows()).map(move |r| values[(r, c)].to_bits()))
                .collect::<Vec<u64>>()
        };
        let grids = |duration: f64| {
            [
                Grid { step: 0.004, count: 300 },
                Grid { step: 0.001, count: (duration / 0.001) as usize },
                Grid { step: 0.004, count: (duration / 0.004) as usize },
            ]
        };
        for case in [&first, &second, &first] {
            let (signals, end) = (case.signals(), case.scenario.duration);
            let own = Trajectory::one_sided(&case.basis, &case.system, &case.wheels, &signals, end)
                .expect("the record");
            let shared = Trajectory::one_sided_in(&library, &signals, end).expect("the record");
            let own_linear = Trajectory::new(&case.basis, &signals, end);
            let shared_linear = Trajectory::linear_in(&library, &signals, end);
            for grid in grids(end) {
                assert_eq!(
                    bits(&shared.sample(grid, &case.channels)),
                    bits(&own.sample(grid, &case.channels))
                );
                assert_eq!(
                    bits(&shared_linear.sample(grid, &case.channels)),
                    bits(&own_linear.sample(grid, &case.channels))
                );
            }
        }
        assert!(library.tables_held() > 1, "the library keeps the regimes' tables");
    }
}
