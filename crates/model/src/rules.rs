//! The one rule for each number a model holds. Validation (the `Checker`,
//! which places each problem at its value in the file) and
//! [`crate::Model::set_parameter`] (which has no file, and reports the
//! first) judge values through these functions only, so a sweep, a fit or
//! a study step refuses exactly what a file with the same value would.

use crate::error::Problem;
use crate::model::{LARGEST_MAGNITUDE, SMALLEST_MAGNITUDE};

/// A number railmodal computes with: finite, and 0 or between
/// [`SMALLEST_MAGNITUDE`] and [`LARGEST_MAGNITUDE`] in magnitude.
pub(crate) fn magnitude(value: f64, what: impl FnOnce() -> String) -> Option<Problem> {
    if !value.is_finite() {
        Some(Problem::NonFinite { what: what(), value })
    } else if value != 0.0 && !(SMALLEST_MAGNITUDE..=LARGEST_MAGNITUDE).contains(&value.abs()) {
        Some(Problem::OutOfRange { what: what(), value })
    } else {
        None
    }
}

/// A mass or a duration: above zero (a value already refused, NaN, is not
/// judged again).
pub(crate) fn positive(value: f64, what: impl FnOnce() -> String, unit: &'static str) -> Option<Problem> {
    (value.is_finite() && value <= 0.0).then(|| Problem::NotPositive { what: what(), value, unit })
}

/// An inertia, a stiffness, a damping, a size: zero or above.
pub(crate) fn non_negative(value: f64, what: impl FnOnce() -> String, unit: &'static str) -> Option<Problem> {
    (value.is_finite() && value < 0.0).then(|| Problem::Negative { what: what(), value, unit })
}

/// Which of a body's numbers a problem is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BodyValue {
    Mass,
    Jx,
    Jy,
    /// The mass of load `i`.
    LoadMass(usize),
    /// The size of load `i` along axis `axis`.
    LoadSize(usize, usize),
}

/// A load's numbers as the rules see them: name, mass, size along x, y, z.
pub(crate) type LoadValues<'a> = (&'a str, f64, [f64; 3]);

/// The problems of a body's own numbers (mass, jx, jy, each load's mass
/// and size), in the file's order; its combined inertia is
/// `inertia_problems`' to judge.
pub(crate) fn body_problems(
    name: &str,
    [mass, jx, jy]: [f64; 3],
    loads: &[LoadValues<'_>],
) -> Vec<(BodyValue, Problem)> {
    let mut problems = Vec::new();
    problems.extend(positive(mass, || format!("mass of body `{name}`"), " kg").map(|p| (BodyValue::Mass, p)));
    problems
        .extend(non_negative(jx, || format!("jx of body `{name}`"), " kg·m²").map(|p| (BodyValue::Jx, p)));
    problems
        .extend(non_negative(jy, || format!("jy of body `{name}`"), " kg·m²").map(|p| (BodyValue::Jy, p)));
    for (index, &(load, mass, size)) in loads.iter().enumerate() {
        let describe = |what: &str| format!("{what} of load `{load}` on body `{name}`");
        problems.extend(positive(mass, || describe("mass"), " kg").map(|p| (BodyValue::LoadMass(index), p)));
        for (axis, extent) in size.into_iter().enumerate() {
            let axis_name = ["x", "y", "z"][axis];
            problems.extend(
                non_negative(extent, || describe(&format!("size along {axis_name}")), " m")
                    .map(|p| (BodyValue::LoadSize(index, axis), p)),
            );
        }
    }
    problems
}

/// Which of a link's fields a problem is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LinkValue {
    Stiffness,
    Damping,
    /// The link as a whole (neither spring nor damper), placed at its name.
    Whole,
}

/// The problems of a link's stiffness and damping: neither negative, and
/// not both zero.
pub(crate) fn link_problems(name: &str, stiffness: f64, damping: f64) -> Vec<(LinkValue, Problem)> {
    let mut problems = Vec::new();
    problems.extend(
        non_negative(stiffness, || format!("stiffness of link `{name}`"), " N/m")
            .map(|p| (LinkValue::Stiffness, p)),
    );
    problems.extend(
        non_negative(damping, || format!("damping of link `{name}`"), " N·s/m")
            .map(|p| (LinkValue::Damping, p)),
    );
    if stiffness == 0.0 && damping == 0.0 {
        problems.push((LinkValue::Whole, Problem::EmptyLink { link: name.to_owned() }));
    }
    problems
}
