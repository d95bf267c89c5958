//! What each mode does: kinetic-energy shares per DOF and per body, modal
//! masses, nodal lines, and a one-line description.

use faer::{Mat, Side};
use railmodal_assembly::System;
use railmodal_model::{DofKind, LinkEnd, Model};

use crate::undamped::Modes;

/// A line in the plan of a body where its vertical motion in a mode is zero.
#[derive(Clone, Debug, PartialEq)]
pub struct NodalLine {
    /// The body, by index into the model's bodies.
    pub body: usize,
    /// The point of the line nearest the body's centre of mass (x, y), m.
    pub point: [f64; 2],
    /// A unit vector along the line.
    pub direction: [f64; 2],
    /// Distance from the body's centre of mass to the line, m.
    pub distance: f64,
}

/// The description of one undamped mode.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeSummary {
    /// Share of the mode's kinetic energy in each DOF: `ψ_i² / |ψ|²` with
    /// `ψ = M^½ φ` the mode in mass-weighted coordinates (`M^½` the
    /// symmetric square root, `|ψ|² = φᵀ M φ`). Each share is in [0, 1] and
    /// they sum to 1 for any inertia; where M is diagonal (no product of
    /// inertia) the share is `M_ii φ_i² / φᵀ M φ`. See docs/theory.md.
    pub dof_shares: Vec<f64>,
    /// Share of the mode's kinetic energy in each body (each in [0, 1]): the
    /// sum of its DOFs' shares, which is exactly `φ_bᵀ M_b φ_b / φᵀ M φ`
    /// (M is block-diagonal by body, and so is `M^½`).
    pub body_shares: Vec<f64>,
    /// The mode in mass-weighted coordinates, `ψ = M^½ φ / |M^½ φ|`: the
    /// signed square roots of the DOF shares, comparable across
    /// translations and rotations.
    pub mass_weighted: Vec<f64>,
    /// Generalised mass of the shape scaled so that its largest component
    /// is 1 (kg, or kg·m² when that component is an angle).
    pub modal_mass: f64,
    /// Effective mass in vertical translation, `(φᵀ M r)²` with r the rigid
    /// lift of every body: the effective masses of all modes add up to the
    /// mass of the bodies that bounce.
    pub effective_vertical_mass: f64,
    /// Nodal lines that cross a body's plan extent (the bounding box of its
    /// centre of mass, links, sensors and loads).
    pub nodal_lines: Vec<NodalLine>,
    /// The DOFs that carry most of the energy, largest first, with shares.
    pub dominant: Vec<(usize, f64)>,
    /// A one-line description such as "body bounce + pitch (in phase)" or
    /// "body pitch, bogie-1 + bogie-2 bounce (antiphase)"; see
    /// [`summarise`].
    pub description: String,
}

/// Shares of at least this size make a DOF dominant (up to 90 % in all).
const DOMINANT_SHARE: f64 = 0.1;

/// Nodal lines are reported for bodies with at least this share of a
/// mode's energy: a body that hardly moves has a "line" made of rounding.
const NODAL_LINE_SHARE: f64 = 1e-3;

/// Summaries of every mode.
///
/// The description names the dominant DOFs (shares of at least 10 %, up to
/// 90 % in all) grouped by body in DOF order; bodies whose dominant DOFs
/// are of the same kinds form one group ("bogie-1 + bogie-2 bounce"). A
/// group says how its motions are phased: two bodies "(in phase)" when
/// each of the group's DOFs has the same sign in both, "(antiphase)" when
/// opposite (more bodies: which of them move against the first; kinds that
/// disagree are phased one by one, "(bounce in phase, pitch antiphase)");
/// one body with two coupled DOFs, such as "plate roll + pitch
/// (antiphase)", by the signs of the two coordinates with the sign
/// conventions of the model (roll: the left side rises; pitch: the front
/// goes down).
pub fn summarise(model: &Model, system: &System, modes: &Modes) -> Vec<ModeSummary> {
    let extents = body_extents(model);
    let root = mass_root(&system.mass);
    // M Φ and M^½ Φ for every mode at once (one product each, instead of a
    // strided matrix–vector product per mode).
    let context = Context {
        extents,
        mass_shapes: &system.mass * &modes.shapes,
        root_shapes: &root * &modes.shapes,
        body_dofs: body_dofs(model),
    };
    (0..modes.len()).map(|k| summarise_mode(model, &context, &modes.shapes, k)).collect()
}

/// What every mode's summary needs, computed once.
struct Context {
    extents: Vec<[f64; 4]>,
    mass_shapes: Mat<f64>,
    root_shapes: Mat<f64>,
    /// Per body, the index of its bounce, roll and pitch DOF (if it has it).
    body_dofs: Vec<[Option<usize>; 3]>,
}

fn body_dofs(model: &Model) -> Vec<[Option<usize>; 3]> {
    let mut table = vec![[None; 3]; model.bodies.len()];
    for (index, dof) in model.dofs.iter().enumerate() {
        let slot = match dof.kind {
            DofKind::Bounce => 0,
            DofKind::Roll => 1,
            DofKind::Pitch => 2,
        };
        table[dof.body][slot] = Some(index);
    }
    table
}

/// The symmetric positive definite square root of the (symmetric positive
/// definite) mass matrix, `M^½ M^½ = M`.
///
/// Computed block by block: the DOFs that the mass matrix couples (a body's
/// roll and pitch through Dxy) form a block, whose root comes from its
/// eigendecomposition `V Λ^½ Vᵀ`; an uncoupled DOF's root is `√M_ii`, so
/// where M is diagonal the shares are exactly `M_ii φ_i² / φᵀ M φ`.
pub(crate) fn mass_root(mass: &Mat<f64>) -> Mat<f64> {
    let n = mass.nrows();
    let mut root = Mat::<f64>::zeros(n, n);
    let mut seen = vec![false; n];
    for first in 0..n {
        if seen[first] {
            continue;
        }
        // The connected component of `first` in the graph of M's nonzero
        // off-diagonal entries.
        let mut block = vec![first];
        seen[first] = true;
        let mut next = 0;
        while next < block.len() {
            let i = block[next];
            next += 1;
            for j in 0..n {
                if !seen[j] && (mass[(i, j)] != 0.0 || mass[(j, i)] != 0.0) {
                    seen[j] = true;
                    block.push(j);
                }
            }
        }
        block.sort_unstable();
        if let [i] = block[..] {
            root[(i, i)] = mass[(i, i)].max(0.0).sqrt();
            continue;
        }
        let size = block.len();
        let sub =
            Mat::from_fn(size, size, |a, b| 0.5 * (mass[(block[a], block[b])] + mass[(block[b], block[a])]));
        let eigen = sub.self_adjoint_eigen(Side::Lower).unwrap_or_else(|error| {
            panic!("a symmetric {size}×{size} block of the mass matrix has no eigendecomposition: {error:?}")
        });
        let (vectors, values) = (eigen.U(), eigen.S());
        for a in 0..size {
            for b in a..size {
                let entry: f64 =
                    (0..size).map(|c| vectors[(a, c)] * values[c].max(0.0).sqrt() * vectors[(b, c)]).sum();
                root[(block[a], block[b])] = entry;
                root[(block[b], block[a])] = entry;
            }
        }
    }
    root
}

fn summarise_mode(model: &Model, context: &Context, shapes: &Mat<f64>, k: usize) -> ModeSummary {
    let n = shapes.nrows();
    let phi: Vec<f64> = (0..n).map(|i| shapes[(i, k)]).collect();
    let m_phi: Vec<f64> = (0..n).map(|i| context.mass_shapes[(i, k)]).collect();
    let norm: f64 = phi.iter().zip(&m_phi).map(|(a, b)| a * b).sum();
    let psi: Vec<f64> = (0..n).map(|i| context.root_shapes[(i, k)]).collect();
    let energy: f64 = psi.iter().map(|v| v * v).sum();
    let dof_shares: Vec<f64> = psi.iter().map(|v| v * v / energy).collect();
    let length = energy.sqrt();
    let mass_weighted: Vec<f64> = psi.iter().map(|v| v / length).collect();
    let mut body_shares = vec![0.0; model.bodies.len()];
    for (dof, share) in model.dofs.iter().zip(&dof_shares) {
        body_shares[dof.body] += share;
    }
    let peak = phi.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let modal_mass = norm / (peak * peak);
    let lift: f64 =
        model.dofs.iter().zip(&m_phi).filter(|(dof, _)| dof.kind == DofKind::Bounce).map(|(_, v)| v).sum();
    let effective_vertical_mass = lift * lift / norm;

    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| dof_shares[b].total_cmp(&dof_shares[a]).then(a.cmp(&b)));
    let mut dominant = Vec::new();
    let mut total = 0.0;
    for &i in &order {
        if dominant.is_empty() || (dof_shares[i] >= DOMINANT_SHARE && total < 0.9) {
            dominant.push((i, dof_shares[i]));
            total += dof_shares[i];
        }
    }
    let description = describe(model, &phi, &dominant);

    let nodal_lines = (0..model.bodies.len())
        .filter(|&body| body_shares[body] >= NODAL_LINE_SHARE)
        .filter_map(|body| nodal_line(model, &phi, body, &context.body_dofs[body]))
        .filter(|line| crosses(line, &context.extents[line.body]))
        .collect();
    ModeSummary {
        dof_shares,
        body_shares,
        mass_weighted,
        modal_mass,
        effective_vertical_mass,
        nodal_lines,
        dominant,
        description,
    }
}

/// The description of a mode from its dominant DOFs (see [`summarise`]).
fn describe(model: &Model, phi: &[f64], dominant: &[(usize, f64)]) -> String {
    let mut dofs: Vec<usize> = dominant.iter().map(|&(i, _)| i).collect();
    dofs.sort_unstable();
    // Each body with its dominant DOFs, in DOF order.
    let mut parts: Vec<(usize, Vec<usize>)> = Vec::new();
    for i in dofs {
        match parts.last_mut() {
            Some((body, members)) if *body == model.dofs[i].body => members.push(i),
            _ => parts.push((model.dofs[i].body, vec![i])),
        }
    }
    let kinds = |members: &[usize]| members.iter().map(|&i| model.dofs[i].kind).collect::<Vec<_>>();
    // Bodies doing the same kinds of motion form one group.
    let mut groups: Vec<Vec<(usize, Vec<usize>)>> = Vec::new();
    for part in parts {
        match groups.iter_mut().find(|group| kinds(&group[0].1) == kinds(&part.1)) {
            Some(group) => group.push(part),
            None => groups.push(vec![part]),
        }
    }
    let text = groups.iter().map(|group| describe_group(model, phi, group)).collect::<Vec<_>>().join(", ");
    // Two bodies each in one DOF of its own kind ("body pitch, bogie-2
    // bounce"): two modes can share that, so say how the two are phased.
    if let [first, second] = &groups[..]
        && let ([(_, first)], [(_, second)]) = (&first[..], &second[..])
        && let ([a], [b]) = (&first[..], &second[..])
        && let Some(opposed) = opposed(phi[*a], phi[*b])
    {
        return format!("{text} ({})", phase_word(opposed));
    }
    text
}

/// "bogie-1 + bogie-2 bounce (antiphase)", "plate roll + pitch (in phase)".
fn describe_group(model: &Model, phi: &[f64], group: &[(usize, Vec<usize>)]) -> String {
    let names: Vec<&str> = group.iter().map(|(body, _)| model.bodies[*body].name.as_str()).collect();
    let members = &group[0].1;
    let kinds: Vec<&str> = members.iter().map(|&i| model.dofs[i].kind.as_str()).collect();
    let text = format!("{} {}", names.join(" + "), kinds.join(" + "));
    if let [(_, members)] = group {
        // One body: the phase of two coupled DOFs (three: none; the nodal
        // line says more than a phase could).
        return match members[..] {
            [a, b] => match opposed(phi[a], phi[b]) {
                Some(opposed) => format!("{text} ({})", phase_word(opposed)),
                None => text,
            },
            _ => text,
        };
    }
    // Several bodies doing the same: per kind, the bodies (by place in the
    // group) that move against the first.
    let mut against: Vec<Vec<usize>> = Vec::with_capacity(members.len());
    for c in 0..members.len() {
        let first = phi[group[0].1[c]];
        let mut bodies = Vec::new();
        for (g, (_, others)) in group.iter().enumerate().skip(1) {
            match opposed(first, phi[others[c]]) {
                Some(true) => bodies.push(g),
                Some(false) => {}
                None => return text,
            }
        }
        against.push(bodies);
    }
    let words = |bodies: &[usize]| match bodies {
        [] => phase_word(false).to_owned(),
        [_] if group.len() == 2 => phase_word(true).to_owned(),
        _ => format!("{} antiphase", bodies.iter().map(|&g| names[g]).collect::<Vec<_>>().join(" + ")),
    };
    let phase = if against.windows(2).all(|pair| pair[0] == pair[1]) {
        words(&against[0])
    } else {
        let separator = if group.len() == 2 { " " } else { ": " };
        kinds
            .iter()
            .zip(&against)
            .map(|(kind, bodies)| format!("{kind}{separator}{}", words(bodies)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!("{text} ({phase})")
}

/// Whether two components of a shape move against each other; None when
/// either is zero (no sign to compare).
fn opposed(a: f64, b: f64) -> Option<bool> {
    let product = a * b;
    (product != 0.0).then_some(product < 0.0)
}

/// "antiphase" or "in phase".
fn phase_word(opposed: bool) -> &'static str {
    if opposed { "antiphase" } else { "in phase" }
}

/// Where `w + (y − Y) φx − (x − X) φy = 0` on body `body`, if it turns
/// (`dofs`: its bounce, roll and pitch DOF).
fn nodal_line(model: &Model, phi: &[f64], body: usize, dofs: &[Option<usize>; 3]) -> Option<NodalLine> {
    let [w, roll, pitch] = dofs.map(|dof| dof.map_or(0.0, |i| phi[i]));
    // The gradient of u over the plan is (−φy, φx).
    let gradient = [-pitch, roll];
    let length = gradient[0].hypot(gradient[1]);
    let scale = phi.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if length <= 1e-9 * scale {
        return None;
    }
    let [cx, cy, _] = model.bodies[body].mass_properties.centre_of_mass;
    // u = w + gradient · (p − c) = 0 nearest c: p = c − w gradient / |gradient|².
    let point = [cx - w * gradient[0] / (length * length), cy - w * gradient[1] / (length * length)];
    Some(NodalLine { body, point, direction: [roll / length, pitch / length], distance: w.abs() / length })
}

/// [x_min, x_max, y_min, y_max] of what is attached to each body: one pass
/// over the links and sensors, so the work grows with the model's size.
fn body_extents(model: &Model) -> Vec<[f64; 4]> {
    let mut extents: Vec<[f64; 4]> = model
        .bodies
        .iter()
        .map(|body| {
            let [cx, cy, _] = body.mass_properties.centre_of_mass;
            [cx, cx, cy, cy]
        })
        .collect();
    let include = |extent: &mut [f64; 4], x: f64, y: f64| {
        extent[0] = extent[0].min(x);
        extent[1] = extent[1].max(x);
        extent[2] = extent[2].min(y);
        extent[3] = extent[3].max(y);
    };
    for link in &model.links {
        let (x, y) = (link.at[0].value, link.at[1].value);
        include(&mut extents[link.upper], x, y);
        if let LinkEnd::Body(lower) = link.lower
            && lower != link.upper
        {
            include(&mut extents[lower], x, y);
        }
    }
    for sensor in &model.sensors {
        include(&mut extents[sensor.body], sensor.at[0].value, sensor.at[1].value);
    }
    for (extent, body) in extents.iter_mut().zip(&model.bodies) {
        for load in &body.loads {
            let [x, y, _] = load.position.clone().map(|q| q.value);
            let [a, b, _] = load.size.clone().map(|q| q.value);
            include(extent, x - a / 2.0, y - b / 2.0);
            include(extent, x + a / 2.0, y + b / 2.0);
        }
    }
    extents
}

/// Whether the line crosses the rectangle (touching counts).
fn crosses(line: &NodalLine, extent: &[f64; 4]) -> bool {
    // The signed distance of each corner from the line changes sign.
    let normal = [-line.direction[1], line.direction[0]];
    let corners =
        [[extent[0], extent[2]], [extent[0], extent[3]], [extent[1], extent[2]], [extent[1], extent[3]]];
    let sides: Vec<f64> = corners
        .iter()
        .map(|c| (c[0] - line.point[0]) * normal[0] + (c[1] - line.point[1]) * normal[1])
        .collect();
    let min = sides.iter().copied().fold(f64::INFINITY, f64::min);
    let max = sides.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    min <= 0.0 && max >= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn max_difference(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
        let mut worst = 0.0f64;
        for i in 0..a.nrows() {
            for j in 0..a.ncols() {
                worst = worst.max((a[(i, j)] - b[(i, j)]).abs());
            }
        }
        worst
    }

    #[test]
    fn the_mass_root_squares_to_the_mass_matrix_and_is_the_closed_form_per_block() {
        // The spatial plate: Dxy ≠ 0 couples roll and pitch.
        let system = System::new(&railmodal_catalogue::model("spatial"));
        let mass = &system.mass;
        assert!(mass[(1, 2)] != 0.0, "the fixture has a product of inertia");
        let root = mass_root(mass);
        let squared = &root * &root;
        let scale = (0..3).map(|i| mass[(i, i)]).fold(0.0, f64::max);
        assert!(max_difference(&squared, mass) < 1e-14 * scale, "{:?}", squared);
        assert!(max_difference(&root, &root.transpose().to_owned()) == 0.0, "symmetric");
        // Bounce is uncoupled: its root is √m exactly.
        assert_eq!(root[(0, 0)], mass[(0, 0)].sqrt());
        assert_eq!((root[(0, 1)], root[(0, 2)]), (0.0, 0.0));
        // The 2×2 closed form: √A = (A + s I) / t, s = √det A, t = √(tr A + 2s).
        let (a, b, c) = (mass[(1, 1)], mass[(1, 2)], mass[(2, 2)]);
        let s = (a * c - b * b).sqrt();
        let t = (a + c + 2.0 * s).sqrt();
        for (got, expected) in
            [(root[(1, 1)], (a + s) / t), (root[(1, 2)], b / t), (root[(2, 2)], (c + s) / t)]
        {
            assert!((got - expected).abs() < 1e-14 * expected.abs().max(1e-3), "{got} vs {expected}");
        }
    }

    #[test]
    fn a_diagonal_mass_matrix_has_the_elementwise_root() {
        let mass = Mat::from_fn(4, 4, |i, j| if i == j { [2.0, 3.0, 0.5, 7.0][i] } else { 0.0 });
        let root = mass_root(&mass);
        let expected = Mat::from_fn(4, 4, |i, j| if i == j { mass[(i, i)].sqrt() } else { 0.0 });
        assert_eq!(max_difference(&root, &expected), 0.0);
    }

    #[test]
    fn blocks_are_found_however_the_coupled_dofs_are_ordered() {
        // DOFs 0 and 3 coupled, 1 and 2 alone: the root couples only 0 and 3.
        let mut mass = Mat::from_fn(4, 4, |i, j| if i == j { [2.0, 3.0, 0.5, 7.0][i] } else { 0.0 });
        mass[(0, 3)] = 1.0;
        mass[(3, 0)] = 1.0;
        let root = mass_root(&mass);
        assert!(max_difference(&(&root * &root), &mass) < 1e-14 * 7.0);
        for (i, j) in [(0, 1), (0, 2), (1, 2), (1, 3), (2, 3)] {
            assert_eq!((root[(i, j)], root[(j, i)]), (0.0, 0.0), "({i}, {j})");
        }
        assert_eq!(root[(1, 1)], 3.0f64.sqrt());
    }

    /// Three identical plates in a row, each bouncing, rolling and pitching.
    fn three_plates() -> Model {
        let body = |name: &str, x: f64| {
            format!(
                "Body(name: \"{name}\", dofs: [Bounce, Roll, Pitch], mass: 10.0, centre_of_mass: ({x}, 0.0, 0.0), inertia: (jx: 1.0, jy: 1.0))"
            )
        };
        let text = format!(
            "Model(name: \"three\", bodies: [{}, {}, {}], links: [{}])",
            body("a", 0.0),
            body("b", 2.0),
            body("c", 4.0),
            ["a", "b", "c"]
                .iter()
                .enumerate()
                .flat_map(|(index, name)| {
                    let x = 2.0 * index as f64;
                    [(0.5, 0.5, "Left"), (-0.5, 0.5, "Left"), (0.0, -0.5, "Right")].into_iter().enumerate().map(
                        move |(corner, (dx, y, rail))| {
                            format!(
                                "Link(name: \"{name}{corner}\", at: ({}, {y}), upper: \"{name}\", lower: Rail({rail}), stiffness: 100.0)",
                                x + dx
                            )
                        },
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        );
        Model::from_ron("three", &text).expect("valid").0
    }

    /// The description of a shape given DOF by DOF (a.bounce, a.roll,
    /// a.pitch, b.bounce, …), every nonzero component dominant.
    fn description(model: &Model, phi: [f64; 9]) -> String {
        let dominant: Vec<(usize, f64)> = (0..9).filter(|&i| phi[i] != 0.0).map(|i| (i, 0.1)).collect();
        describe(model, &phi, &dominant)
    }

    #[test]
    fn descriptions_say_how_bodies_doing_the_same_are_phased() {
        let model = three_plates();
        let d = |phi| description(&model, phi);
        assert_eq!(d([1.0, 0.0, 0.0, 0.9, 0.0, 0.0, 0.0, 0.0, 0.0]), "a + b bounce (in phase)");
        assert_eq!(d([1.0, 0.0, 0.0, -0.9, 0.0, 0.0, 0.0, 0.0, 0.0]), "a + b bounce (antiphase)");
        assert_eq!(d([1.0, 0.0, 0.0, -0.9, 0.0, 0.0, 0.5, 0.0, 0.0]), "a + b + c bounce (b antiphase)");
        assert_eq!(d([-1.0, 0.0, 0.0, 0.9, 0.0, 0.0, 0.5, 0.0, 0.0]), "a + b + c bounce (b + c antiphase)");
        assert_eq!(d([1.0, 0.0, 0.0, 0.9, 0.0, 0.0, 0.5, 0.0, 0.0]), "a + b + c bounce (in phase)");
        // Groups of different kinds are listed apart, each with its phase.
        assert_eq!(d([0.0, 0.0, 0.3, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0]), "a pitch, b + c bounce (antiphase)");
        // Two bodies in one DOF each: two modes can share the DOFs, so the
        // phase between them is said (wagon-C has two "body pitch, bogie-2
        // bounce" modes, one of each phase).
        assert_eq!(d([0.0, 0.5, 0.0, 0.0, 0.0, 0.3, 0.0, 0.0, 0.0]), "a roll, b pitch (in phase)");
        assert_eq!(d([0.0, 0.5, 0.0, 0.0, 0.0, -0.3, 0.0, 0.0, 0.0]), "a roll, b pitch (antiphase)");
        // Two kinds in two bodies: one phase if both kinds agree, else each.
        assert_eq!(d([1.0, 0.0, 0.5, -1.0, 0.0, -0.5, 0.0, 0.0, 0.0]), "a + b bounce + pitch (antiphase)");
        assert_eq!(
            d([1.0, 0.0, 0.5, 1.0, 0.0, -0.5, 0.0, 0.0, 0.0]),
            "a + b bounce + pitch (bounce in phase, pitch antiphase)"
        );
        assert_eq!(
            d([1.0, 0.0, 0.5, 1.0, 0.0, -0.5, 1.0, 0.0, 0.5]),
            "a + b + c bounce + pitch (bounce: in phase, pitch: b antiphase)"
        );
    }

    #[test]
    fn descriptions_say_how_two_coupled_dofs_of_one_body_are_phased() {
        let model = three_plates();
        let d = |phi| description(&model, phi);
        assert_eq!(d([0.0, 0.8, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]), "a roll + pitch (in phase)");
        assert_eq!(d([0.0, 0.8, -0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]), "a roll + pitch (antiphase)");
        assert_eq!(d([-0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]), "a bounce");
        // A component without a sign gives no phase.
        let phi = [0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        assert_eq!(describe(&model, &phi, &[(0, 0.6), (3, 0.4)]), "a + b bounce");
        assert_eq!(describe(&model, &phi, &[(0, 0.6), (1, 0.4)]), "a bounce + roll");
        // Three coupled DOFs: the nodal line says more than a phase could.
        assert_eq!(d([0.5, 0.8, -0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]), "a bounce + roll + pitch");
    }
}
