//! One-sided wheel–rail contact as the steppers see it.
//!
//! Each rail link's wheel is either on its rail — the link then applies the
//! linear model's force `F = N₀ − k (a·q − h) − b (a·q' − h')`, which the
//! linear equations already contain — or flying: the link carries no force,
//! so the flying links' linear force is subtracted from the linear
//! equations, `M q'' = [linear right-hand side] − Σ_flying a F`, and the
//! spring's deflection δ (body end minus wheel) relaxes on its own:
//! `δ = N₀/k` undamped, `b δ' = N₀ − k δ` damped. The wheel's rise above the
//! rail is `r = a·q − h − δ`.
//!
//! A contact wheel lifts when F turns negative, a flying one lands when r
//! does: the event functions are F in contact and r in flight, and an event
//! is a sign change from ≥ 0 to < 0. At a jump of a rail height the rules of
//! [`Wheels::at_breakpoint`] apply.
//!
//! Between breakpoints both steppers find events by one search,
//! [`Wheels::first_event`]: each step's event functions are checked at
//! [`CHECKS`] points and the first sign change is bisected, on states the
//! stepper supplies through [`StepStates`] (RK45's dense output, Newmark's
//! Hermite interpolant).
//!
//! Everything is written from the wheels' rows a, not from matrices of each
//! contact regime (the closed form builds those; this crate is its
//! independent check).

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use railmodal_assembly::System;
use railmodal_response::Wheel;

use crate::dynamics::{Dynamics, Interval};
use crate::error::TimestepError;
use crate::{ContactEvent, EventKind};

/// The most lift-offs and touchdowns an integration may have.
pub(crate) const MAX_EVENTS: usize = 1_000_000;
/// The event functions are checked at the step's end and at the interior
/// points j/CHECKS of every step (at any useful tolerance an RK45 step is a
/// small fraction of the fastest period, so a dip below zero and back
/// within 1/8 of a step is not a concern).
const CHECKS: usize = 8;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

/// One wheel's numbers.
#[derive(Clone, Debug)]
pub(crate) struct Link {
    pub name: String,
    /// The link, by index into the model's links.
    pub link: usize,
    /// a (n).
    pub row: Vec<f64>,
    /// M⁻¹ a (n): the acceleration a unit force of the link gives.
    pub pushed: Vec<f64>,
    pub stiffness: f64,
    pub damping: f64,
    pub static_force: f64,
    /// The column of Ke and Be, the index of the signal.
    pub input: usize,
}

impl Link {
    pub(crate) fn is_damped(&self) -> bool {
        self.damping > 0.0
    }

    /// The free length's deflection `N₀/k` (0 without a spring).
    fn free_deflection(&self) -> f64 {
        if self.stiffness > 0.0 { self.static_force / self.stiffness } else { 0.0 }
    }

    /// The linear force `N₀ − k (a·q − h) − b (a·q' − h')`.
    pub(crate) fn force(&self, q: &[f64], v: &[f64], heights: &[f64], rates: &[f64]) -> f64 {
        self.static_force
            - self.stiffness * (dot(&self.row, q) - heights[self.input])
            - self.damping * (dot(&self.row, v) - rates[self.input])
    }

    /// The rise `a·q − h − δ`.
    pub(crate) fn rise(&self, q: &[f64], heights: &[f64], deflection: f64) -> f64 {
        dot(&self.row, q) - heights[self.input] - deflection
    }

    /// δ' in flight: `(N₀ − k δ)/b` damped, 0 undamped.
    pub(crate) fn deflection_rate(&self, deflection: f64) -> f64 {
        if self.is_damped() { (self.static_force - self.stiffness * deflection) / self.damping } else { 0.0 }
    }

    /// δ a time `tau` later in flight, exactly: `N₀/k + (δ − N₀/k) e^{−k τ/b}`
    /// (constant undamped, or damped without a spring).
    pub(crate) fn relaxed(&self, deflection: f64, tau: f64) -> f64 {
        if !self.is_damped() {
            deflection
        } else if self.stiffness > 0.0 {
            let free = self.free_deflection();
            free + (deflection - free) * (-self.stiffness * tau / self.damping).exp()
        } else {
            deflection + self.static_force / self.damping * tau
        }
    }

    /// The deflection a wheel lifting now takes: continuous (`a·q − h`)
    /// damped; the free length undamped (the massless wheel follows its
    /// spring, which cannot stay stretched).
    fn lift_deflection(&self, q: &[f64], heights: &[f64]) -> f64 {
        if self.is_damped() { dot(&self.row, q) - heights[self.input] } else { self.free_deflection() }
    }

    /// The event function: F in contact, r in flight.
    pub(crate) fn event(
        &self,
        flying: bool,
        q: &[f64],
        v: &[f64],
        heights: &[f64],
        rates: &[f64],
        deflection: f64,
    ) -> f64 {
        if flying { self.rise(q, heights, deflection) } else { self.force(q, v, heights, rates) }
    }

    /// `v += M⁻¹ a · impulse`.
    fn push(&self, impulse: f64, v: &mut [f64]) {
        for (v, p) in v.iter_mut().zip(&self.pushed) {
            *v += p * impulse;
        }
    }
}

/// The wheels of a one-sided integration (none in the linear model).
#[derive(Clone, Debug, Default)]
pub(crate) struct Wheels {
    pub list: Vec<Link>,
}

impl Wheels {
    /// # Panics
    /// If a wheel's row is not n long or its input is not a rail input.
    pub(crate) fn new(system: &System, wheels: &[Wheel]) -> Result<Self, TimestepError> {
        let n = system.len();
        if wheels.is_empty() {
            return Ok(Wheels::default());
        }
        let factor = system.mass.llt(Side::Lower).map_err(|_| TimestepError::MassNotPositiveDefinite)?;
        let rows = Mat::from_fn(n, wheels.len(), |i, w| wheels[w].row[i]);
        for wheel in wheels {
            assert_eq!(wheel.row.len(), n, "wheel {}: one row entry per DOF", wheel.name);
            assert!(wheel.input < system.inputs.len(), "wheel {}: not a rail input", wheel.name);
        }
        let pushed = factor.solve(&rows);
        let list = wheels
            .iter()
            .enumerate()
            .map(|(w, wheel)| Link {
                name: wheel.name.clone(),
                link: wheel.link,
                row: wheel.row.clone(),
                pushed: (0..n).map(|i| pushed[(i, w)]).collect(),
                stiffness: wheel.stiffness,
                damping: wheel.damping,
                static_force: wheel.static_force,
                input: wheel.input,
            })
            .collect();
        Ok(Wheels { list })
    }

    pub(crate) fn len(&self) -> usize {
        self.list.len()
    }

    /// Removes the flying links' linear force from a linear acceleration:
    /// `q'' −= Σ_flying M⁻¹ a F`.
    pub(crate) fn correct(
        &self,
        flying: &[bool],
        q: &[f64],
        v: &[f64],
        heights: &[f64],
        rates: &[f64],
        acceleration: &mut [f64],
    ) {
        for (link, _) in self.list.iter().zip(flying).filter(|(_, flying)| **flying) {
            link.push(-link.force(q, v, heights, rates), acceleration);
        }
    }

    /// Refuses a start with a wheel in tension: the static force on the
    /// heights at t = 0, `N₀ − k (a·q₀ − h(0))`, below zero by more than
    /// the rounding of its terms (an unloaded wheel may come out at −10⁻¹³ N).
    pub(crate) fn check_start(&self, q: &[f64], heights: &[f64]) -> Result<(), TimestepError> {
        for (index, link) in self.list.iter().enumerate() {
            let (lifted, height) = (dot(&link.row, q), heights[link.input]);
            let force = link.static_force - link.stiffness * (lifted - height);
            let rounding = 64.0
                * f64::EPSILON
                * (link.static_force.abs() + link.stiffness * (lifted.abs() + height.abs()));
            if force < -rounding {
                return Err(TimestepError::TensileStaticForce { wheel: link.name.clone(), index, force });
            }
        }
        Ok(())
    }

    /// Switches wheel `index` (lift-off or touchdown) at `time` without an
    /// impulse, and records the event.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn switch(
        &self,
        index: usize,
        time: f64,
        q: &[f64],
        heights: &[f64],
        flying: &mut [bool],
        deflection: &mut [f64],
        events: &mut Vec<ContactEvent>,
        at_jump: bool,
    ) -> Result<(), TimestepError> {
        let kind = if flying[index] {
            flying[index] = false;
            EventKind::Touchdown
        } else {
            flying[index] = true;
            deflection[index] = self.list[index].lift_deflection(q, heights);
            EventKind::Lift
        };
        push_event(events, ContactEvent { time, wheel: index, kind, at_jump })
    }

    /// At a breakpoint (the start of `interval`, after the state has
    /// reached it): the jumps of the rail heights and the contact checks.
    ///
    /// Per wheel, with Δh its rail's jump:
    /// - in contact, damped, Δh < 0: no impulse (a damper cannot pull); the
    ///   wheel flies from where it was, δ = a·q − h(t−), rise −Δh;
    /// - in contact, damped, Δh > 0: the damper's impulse `b Δh a`;
    /// - in contact, undamped: nothing;
    /// - flying: if the rail overtook the wheel (rise(t+) < 0) it lands, a
    ///   damped link with the impulse `b · overlap · a`.
    ///
    /// The rail inputs without a wheel take the linear impulse `Be Δh`.
    /// Then, with every impulse applied, a contact wheel whose force is
    /// negative lifts, and a flying one with rise exactly 0 and falling
    /// lands. `fresh` marks the wheels that switched.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn at_breakpoint(
        &self,
        dynamics: &Dynamics,
        interval: &Interval,
        q: &[f64],
        v: &mut [f64],
        flying: &mut [bool],
        deflection: &mut [f64],
        fresh: &mut [bool],
        events: &mut Vec<ContactEvent>,
    ) -> Result<(), TimestepError> {
        let time = interval.start;
        let (heights, rates, jumps) = (&interval.heights, &interval.rates, &interval.jumps);
        fresh.fill(false);
        if self.list.is_empty() {
            dynamics.impulse(jumps, v);
            return Ok(());
        }
        let mut linear = jumps.clone();
        for link in &self.list {
            linear[link.input] = 0.0;
        }
        dynamics.impulse(&linear, v);
        for (index, link) in self.list.iter().enumerate() {
            let jump = jumps[link.input];
            if jump == 0.0 {
                continue;
            }
            if flying[index] {
                let rise = link.rise(q, heights, deflection[index]);
                if rise < 0.0 {
                    if link.is_damped() {
                        link.push(-link.damping * rise, v);
                    }
                    flying[index] = false;
                    fresh[index] = true;
                    push_event(
                        events,
                        ContactEvent { time, wheel: index, kind: EventKind::Touchdown, at_jump: true },
                    )?;
                }
            } else if link.is_damped() {
                if jump < 0.0 {
                    flying[index] = true;
                    fresh[index] = true;
                    deflection[index] = dot(&link.row, q) - (heights[link.input] - jump);
                    push_event(
                        events,
                        ContactEvent { time, wheel: index, kind: EventKind::Lift, at_jump: true },
                    )?;
                } else {
                    link.push(link.damping * jump, v);
                }
            }
        }
        let mut lifted = vec![false; self.list.len()];
        for (index, link) in self.list.iter().enumerate() {
            if !flying[index] && link.force(q, v, heights, rates) < 0.0 {
                lifted[index] = true;
                fresh[index] = true;
                self.switch(index, time, q, heights, flying, deflection, events, true)?;
            }
        }
        for (index, link) in self.list.iter().enumerate() {
            if flying[index] && !lifted[index] {
                let rise = link.rise(q, heights, deflection[index]);
                let falling = dot(&link.row, v) - rates[link.input] - link.deflection_rate(deflection[index]);
                if rise == 0.0 && falling < 0.0 {
                    fresh[index] = true;
                    self.switch(index, time, q, heights, flying, deflection, events, true)?;
                }
            }
        }
        Ok(())
    }

    /// The first event on a step (every wheel's event function taken as
    /// ≥ 0 at its start): its time and the wheels that switch then, those
    /// whose roots lie within [`window`] of the first. The event functions
    /// are checked at the points j/[`CHECKS`] of the span, the last on the
    /// step's end state itself; every wheel negative at the first point
    /// where any is gets its root bisected between that point and the one
    /// before.
    pub(crate) fn first_event(
        &self,
        flying: &[bool],
        interval: &Interval,
        span: Span,
        states: &mut impl StepStates,
        heights: &mut [f64],
    ) -> Option<(f64, Vec<usize>)> {
        let Span { start, end, length } = span;
        let mut brackets: Vec<(usize, f64, f64)> = Vec::new();
        let mut low = start;
        for j in 1..=CHECKS {
            let (theta, time) = if j == CHECKS {
                (None, end)
            } else {
                let theta = j as f64 / CHECKS as f64;
                (Some(theta), start + theta * length)
            };
            states.load(theta);
            interval.heights_into(time, heights);
            for index in 0..self.list.len() {
                if self.current_event(index, flying, &*states, heights, &interval.rates) < 0.0 {
                    brackets.push((index, low, time));
                }
            }
            if !brackets.is_empty() {
                break;
            }
            low = time;
        }
        if brackets.is_empty() {
            return None;
        }
        let roots: Vec<(usize, f64)> = brackets
            .into_iter()
            .map(|(index, low, high)| {
                // The first time with a negative value (the event
                // function is taken as ≥ 0 at `low`), to [`resolution`].
                let (_, root) = railmodal_roots::bisect(
                    low,
                    high,
                    railmodal_roots::MAX_HALVINGS,
                    |low, high| high - low <= resolution(high),
                    |time| {
                        states.load(Some(((time - start) / length).clamp(0.0, 1.0)));
                        interval.heights_into(time, heights);
                        self.current_event(index, flying, &*states, heights, &interval.rates) < 0.0
                    },
                );
                (index, root)
            })
            .collect();
        let first = roots.iter().map(|&(_, root)| root).fold(f64::INFINITY, f64::min);
        let window = window(first);
        Some((first, roots.into_iter().filter(|&(_, root)| root <= first + window).map(|(i, _)| i).collect()))
    }

    /// Wheel `index`'s event function on the current state of `states`, with
    /// the heights at its time.
    fn current_event(
        &self,
        index: usize,
        flying: &[bool],
        states: &impl StepStates,
        heights: &[f64],
        rates: &[f64],
    ) -> f64 {
        let (q, v, deflection) = states.current();
        self.list[index].event(flying[index], q, v, heights, rates, deflection[index])
    }

    /// Switches at `time` every wheel not `fresh` whose event function is
    /// already negative (rounding left it just past a root that another
    /// wheel's event reached first): returns whether any did.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn switch_negative(
        &self,
        time: f64,
        q: &[f64],
        v: &[f64],
        heights: &[f64],
        rates: &[f64],
        flying: &mut [bool],
        deflection: &mut [f64],
        fresh: &mut [bool],
        events: &mut Vec<ContactEvent>,
    ) -> Result<bool, TimestepError> {
        let mut any = false;
        for (index, link) in self.list.iter().enumerate() {
            if !fresh[index] && link.event(flying[index], q, v, heights, rates, deflection[index]) < 0.0 {
                self.switch(index, time, q, heights, flying, deflection, events, false)?;
                fresh[index] = true;
                any = true;
            }
        }
        Ok(any)
    }
}

/// A step's time span for [`Wheels::first_event`]: from `start` to `end`,
/// with θ = (t − start)/`length` (`length` may differ from `end − start` by
/// rounding: each stepper passes the one its interpolant is written in).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Span {
    pub start: f64,
    pub end: f64,
    pub length: f64,
}

/// A step's states as [`Wheels::first_event`] reads them.
pub(crate) trait StepStates {
    /// Makes the state at θ ∈ [0, 1] of the step current, on the stepper's
    /// interpolant; with `None`, the step's end state itself.
    fn load(&mut self, theta: Option<f64>);
    /// The current state: q, v and the springs' deflections δ.
    fn current(&self) -> (&[f64], &[f64], &[f64]);
}

fn push_event(events: &mut Vec<ContactEvent>, event: ContactEvent) -> Result<(), TimestepError> {
    if events.len() >= MAX_EVENTS {
        return Err(TimestepError::TooManyEvents { limit: MAX_EVENTS, time: event.time });
    }
    events.push(event);
    Ok(())
}

/// The time resolution of event location at `time`: 10⁻¹⁴ s, or a few
/// units in the last place where f64 time is coarser.
fn resolution(time: f64) -> f64 {
    (4.0 * f64::EPSILON * time.abs()).max(1e-14)
}

/// Roots closer than this to the first are the same event (wheels with the
/// same event function, up to rounding, switch together).
fn window(time: f64) -> f64 {
    64.0 * resolution(time)
}
