//! proptest strategies for random asymmetric models and track profiles,
//! shared by the property tests of every crate.
//!
//! A random model has 1–4 bodies with random non-empty DOF subsets, random
//! off-centre loads and products of inertia, unequal springs and (when
//! asked) dampers. Each body stands on the rails on three springs at the
//! corners of a random triangle around its centre of mass, so the stiffness
//! matrix is always positive definite; further links join bodies to earlier
//! ones at random points.

use proptest::prelude::*;
use railmodal_model::{
    BodyFile, DofKind, InertiaFile, LinkFile, LoadFile, LowerFile, Model, ModelFile, Num, Parameters,
    ProfileElement, Rail,
};

/// Whether generated links get dampers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Damping {
    /// Springs only.
    None,
    /// Every link also gets a damper.
    All,
    /// Either, at random.
    Either,
}

fn dofs() -> impl Strategy<Value = Vec<DofKind>> {
    // Full 3-DOF bodies half the time: most of the interesting coupling is there.
    prop_oneof![
        Just(vec![DofKind::Bounce, DofKind::Roll, DofKind::Pitch]),
        proptest::sample::subsequence(DofKind::ALL.to_vec(), 1..=3),
    ]
}

/// Load `index` of body `body`: names are unique in a model, across bodies.
fn load(body: usize, index: usize) -> impl Strategy<Value = LoadFile> {
    (
        0.1..100.0f64,
        -1.0..1.0f64,
        -0.5..0.5f64,
        0.0..1.0f64,
        proptest::option::of((0.0..2.0f64, 0.0..1.0f64, 0.0..0.5f64)),
    )
        .prop_map(move |(mass, x, y, z, size)| {
            let (a, b, h) = size.unwrap_or((0.0, 0.0, 0.0));
            LoadFile {
                name: format!("load-{body}-{index}"),
                mass: Num::Value(mass),
                position: (Num::Value(x), Num::Value(y), Num::Value(z)),
                size: (Num::Value(a), Num::Value(b), Num::Value(h)),
            }
        })
}

/// The plan position a body's springs are placed around (its base centre).
#[derive(Clone, Debug)]
struct Placed {
    body: BodyFile,
    centre: (f64, f64),
}

fn body(index: usize) -> impl Strategy<Value = Placed> {
    (
        dofs(),
        1.0..1000.0f64,
        (-3.0..3.0f64, -0.5..0.5f64, 0.0..2.0f64),
        (0.1..100.0f64, 0.1..100.0f64, -0.5..0.5f64),
        proptest::collection::vec(0..2usize, 0..=2),
    )
        .prop_flat_map(move |(dofs, mass, (x, y, z), (jx, jy, correlation), loads)| {
            let loads: Vec<_> = (0..loads.len()).map(|load_index| load(index, load_index)).collect();
            loads.prop_map(move |loads| Placed {
                body: BodyFile {
                    name: format!("body-{index}"),
                    dofs: dofs.clone(),
                    mass: Num::Value(mass),
                    centre_of_mass: (Num::Value(x), Num::Value(y), Num::Value(z)),
                    // |Dxy| < ½ √(Jx Jy): the base inertia stays positive definite.
                    inertia: InertiaFile {
                        jx: Num::Value(jx),
                        jy: Num::Value(jy),
                        dxy: Num::Value(correlation * (jx * jy).sqrt()),
                    },
                    loads,
                },
                centre: (x, y),
            })
        })
}

fn coefficient(damping: Damping) -> BoxedStrategy<(f64, f64)> {
    let stiffness = 1e2..1e6f64;
    match damping {
        Damping::None => stiffness.prop_map(|k| (k, 0.0)).boxed(),
        Damping::All => (stiffness, 1.0..1e3f64).boxed(),
        Damping::Either => (stiffness, prop_oneof![Just(0.0), 1.0..1e3f64]).boxed(),
    }
}

/// A random model file; see the module docs.
pub fn model_file(damping: Damping) -> impl Strategy<Value = ModelFile> {
    (1..=4usize)
        .prop_flat_map(move |count| {
            let bodies: Vec<_> = (0..count).map(body).collect();
            let supports = proptest::collection::vec(
                (
                    0.3..1.5f64,
                    0.0..std::f64::consts::TAU,
                    coefficient(damping),
                    coefficient(damping),
                    coefficient(damping),
                ),
                count,
            );
            let couplings = proptest::collection::vec(
                (0..count, 0..count, -1.0..1.0f64, -0.5..0.5f64, coefficient(damping)),
                0..=2 * count,
            );
            (bodies, supports, couplings)
        })
        .prop_map(|(bodies, supports, couplings)| {
            let mut links = Vec::new();
            for (index, (placed, (radius, angle, first, second, third))) in
                bodies.iter().zip(supports).enumerate()
            {
                for (corner, (k, b)) in [first, second, third].into_iter().enumerate() {
                    let turn = angle + corner as f64 * std::f64::consts::TAU / 3.0;
                    let x = placed.centre.0 + radius * turn.cos();
                    let y = placed.centre.1 + radius * turn.sin() * 0.7;
                    links.push(LinkFile {
                        name: format!("support-{index}-{corner}"),
                        at: (Num::Value(x), Num::Value(y)),
                        upper: placed.body.name.clone(),
                        lower: LowerFile::Rail(if y >= 0.0 { Rail::Left } else { Rail::Right }),
                        stiffness: Num::Value(k),
                        damping: Num::Value(b),
                    });
                }
            }
            for (index, (upper, lower, dx, dy, (k, b))) in couplings.into_iter().enumerate() {
                if upper == lower {
                    continue;
                }
                let centre = bodies[upper].centre;
                links.push(LinkFile {
                    name: format!("coupling-{index}"),
                    at: (Num::Value(centre.0 + dx), Num::Value(centre.1 + dy)),
                    upper: bodies[upper].body.name.clone(),
                    lower: LowerFile::Body(bodies[lower].body.name.clone()),
                    stiffness: Num::Value(k),
                    damping: Num::Value(b),
                });
            }
            ModelFile {
                name: "random model".to_owned(),
                gravity: 9.81,
                parameters: Parameters::default(),
                bodies: bodies.into_iter().map(|placed| placed.body).collect(),
                links,
                sensors: Vec::new(),
            }
        })
}

/// A random model, validated (through its RON text, so that the writer and
/// the reader are exercised too).
pub fn model(damping: Damping) -> impl Strategy<Value = Model> {
    model_file(damping).prop_map(|file| {
        let text = railmodal_model::to_ron(&file);
        match Model::from_ron("random model", &text) {
            Ok((model, _)) => model,
            Err(errors) => panic!("the generator made an invalid model:\n{errors}\n{text}"),
        }
    })
}

/// A random profile element with breakpoints in `-2..2` m.
pub fn profile_element() -> impl Strategy<Value = ProfileElement> {
    prop_oneof![
        (-2.0..2.0f64, 0.0..1.0f64, -0.05..0.05f64)
            .prop_map(|(start, length, height)| ProfileElement::Wedge { start, length, height }),
        (-2.0..2.0f64, 0.0..1.0f64, -0.05..0.05f64)
            .prop_map(|(start, length, height)| ProfileElement::Ramp { start, length, height }),
        (-2.0..2.0f64, -0.05..0.05f64).prop_map(|(at, height)| ProfileElement::Step { at, height }),
        proptest::collection::vec((-2.0..2.0f64, -0.05..0.05f64, proptest::bool::weighted(0.2)), 1..6)
            .prop_map(|mut points| {
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                let mut out = Vec::new();
                for (s, h, jump) in points {
                    out.push((s, h));
                    if jump {
                        out.push((s, -h));
                    }
                }
                ProfileElement::Profile(out)
            }),
    ]
}

/// A proptest configuration with `cases` cases unless the `PROPTEST_CASES`
/// environment variable says otherwise (a struct literal would silently
/// override the variable): small defaults keep the suite CI-friendly, and a
/// long run is `PROPTEST_CASES=10000 cargo test`.
pub fn config(cases: u32) -> ProptestConfig {
    let mut config = ProptestConfig::default();
    if std::env::var_os("PROPTEST_CASES").is_none() {
        config.cases = cases;
    }
    config
}
