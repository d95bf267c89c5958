//! `railmodal template model|scenario|study`: a commented starting file
//! that passes `check` (a study: that `study` runs; docs/format.md
//! describes every field).

use crate::cli::{TemplateArgs, TemplateKind};

/// A model with every kind of field once, each commented.
const MODEL: &str = r#"// A railmodal model (docs/format.md): rigid plates moving vertically
// (bounce, roll, pitch) on linear springs and dampers. SI units throughout:
// kg, m, s, N/m, N·s/m, kg·m². x points forward, y to the left, z up.
Model(
    name: "my vehicle",
    gravity: 9.81, // m/s², along −z; the default
    // Named numbers: any number below may be a name from here, so that
    // `matrices --symbolic` shows it as a symbol and `sweep` and `fit`
    // can vary it.
    parameters: { "m_car": 8000.0, "k_s": 1.0e6, "b_s": 6000.0, "k_p": 8.0e5, "b_p": 4000.0 },
    bodies: [
        Body(
            name: "body",
            dofs: [Bounce, Roll, Pitch], // any non-empty subset
            mass: "m_car",
            centre_of_mass: (0.0, 0.0, 1.2), // (x, y, z), m
            inertia: (jx: 5000.0, jy: 60000.0, dxy: 0.0), // about the centre of mass, kg·m²
            // Loads are solid boxes (or point masses without `size`); the
            // body's mass properties combine them with the base.
            loads: [Load(name: "cargo", mass: 2000.0, position: (1.0, -0.3, 1.6), size: (3.0, 1.5, 0.8))],
        ),
        Body(
            name: "bogie",
            dofs: [Bounce, Roll, Pitch],
            mass: 2000.0,
            centre_of_mass: (0.0, 0.0, 0.5),
            inertia: (jx: 800.0, jy: 1200.0),
        ),
    ],
    // A link is a vertical spring and/or damper at a plan point (x, y)
    // between an upper body and a lower body or a rail.
    links: [
        Link(name: "secondary-L", at: (0.0, 0.9), upper: "body", lower: Body("bogie"), stiffness: "k_s", damping: "b_s"),
        Link(name: "secondary-R", at: (0.0, -0.9), upper: "body", lower: Body("bogie"), stiffness: "k_s", damping: "b_s"),
        Link(name: "front-stay", at: (4.0, 0.0), upper: "body", lower: Rail(Left), stiffness: 2.0e5),
        Link(name: "rear-stay", at: (-4.0, 0.0), upper: "body", lower: Rail(Right), stiffness: 2.0e5),
        Link(name: "wheel-1L", at: (0.9, 0.75), upper: "bogie", lower: Rail(Left), stiffness: "k_p", damping: "b_p"),
        Link(name: "wheel-1R", at: (0.9, -0.75), upper: "bogie", lower: Rail(Right), stiffness: "k_p", damping: "b_p"),
        Link(name: "wheel-2L", at: (-0.9, 0.75), upper: "bogie", lower: Rail(Left), stiffness: "k_p", damping: "b_p"),
        Link(name: "wheel-2R", at: (-0.9, -0.75), upper: "bogie", lower: Rail(Right), stiffness: "k_p", damping: "b_p"),
    ],
    // Outputs besides the DOFs and links: a point's vertical motion, or a
    // relative displacement u_upper − u_lower (a transducer; to a rail, at
    // a wheel's x).
    sensors: [
        Point(name: "cab", body: "body", at: (3.5, 0.5)),
        Relative(name: "suspension-L", upper: "body", lower: Body("bogie"), at: (0.0, 1.0)),
        Relative(name: "axle-1L", upper: "bogie", lower: Rail(Left), at: (0.9, 1.0)),
    ],
)
"#;

/// A scenario with every kind of track element once, each commented.
const SCENARIO: &str = r#"// A railmodal scenario (docs/format.md): a run at constant speed over
// the two rails' height profiles. A link at plan x sees its rail's height
// h(start + speed·t + x); the vehicle starts at rest in static equilibrium.
Scenario(
    name: "my run",
    // Named numbers: any number below may be written as one of these names
    // in double quotes, so that a family of runs differs in one place (an
    // unused name is a warning).
    parameters: { "h_w": 0.02 },
    speed: 10.0,     // m/s, > 0
    start: -10.0,    // track position of the vehicle origin at t = 0, m
    duration: 4.0,   // s
    step: 0.001,     // output sampling step, s
    track: (
        // Each rail's elements add up; heights in m, positions along the
        // track in m.
        left: [
            Wedge(start: 0.0, length: 0.5, height: "h_w"),  // rises over `length`, then drops back
            Ramp(start: 10.0, length: 2.0, height: -0.01), // rises (here falls) and stays
        ],
        right: [
            Step(at: 5.0, height: 0.005),                  // jumps and stays
            Profile([(15.0, 0.0), (16.0, 0.004), (17.0, 0.0)]), // piecewise linear; repeat an s for a jump
            // ProfileFile(path: "track.csv"),             // a measured profile: CSV of s,h beside this file
        ],
    ),
)
"#;

/// A study over the two templates above (saved as `my-vehicle.ron` and
/// `my-run.ron` beside it), every kind of field once, each commented.
const STUDY: &str = r#"// A railmodal study (docs/format.md): many runs of one model over one
// scenario, each configuration setting some of their `parameters`.
// `railmodal study FILE` writes one row per configuration.
Study(
    name: "my study",
    model: "my-vehicle.ron",   // relative to this file
    scenario: "my-run.ron",
    contact: OneSided,         // wheels lift (or `Linear`: bonded to the rails)
    // Each factor is a parameter of the model or of the scenario.
    factors: [
        Factor(name: "k_s", values: Log(from: 5.0e5, to: 2.0e6, steps: 3)),
        Factor(name: "h_w", values: List([0.01, 0.02, 0.03])),
        // Linear(from: …, to: …, steps: …) spaces values evenly.
    ],
    // Grid: every combination, the last factor fastest. Or draw jointly:
    // Random(samples: 1000, seed: 1, method: LatinHypercube) (or Uniform,
    // Sobol), each factor then given as Range(from: …, to: …) or
    // Normal(mean: …, sd: …). Or run the rows of a CSV whose header names
    // the factors: Table(path: "configurations.csv"), `factors` left out.
    design: Grid,
    // Optional pass/fail columns: the largest unloading ΔQ/Q₀ of any wheel,
    // a wheel's largest rise (m, e.g. the flange height), and the largest
    // magnitude of any sensor's acceleration (m/s²).
    limits: (unloading: 0.6, rise: 0.03, acceleration: 5.0),
)
"#;

pub(crate) fn run(args: &TemplateArgs) -> String {
    match args.kind {
        TemplateKind::Model => MODEL.to_owned(),
        TemplateKind::Scenario => SCENARIO.to_owned(),
        TemplateKind::Study => STUDY.to_owned(),
    }
}
