//! The model and scenario files exactly as written (docs/format.md): serde
//! types that mirror the RON text, before names are resolved and values
//! checked. [`crate::Model`] and [`crate::Scenario`] are the validated forms.
//!
//! Every type with fields (the struct variants of [`SensorFile`] and
//! [`ProfileElement`] too) denies unknown fields: a misspelt optional field
//! is an error ([`crate::Problem::UnknownField`]), not a default.

use std::fmt;

use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::number::Num;

fn default_gravity() -> f64 {
    9.81
}

/// A model file: `Model(name: …, bodies: […], links: […], …)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Model", deny_unknown_fields)]
pub struct ModelFile {
    /// Free-text name of the model.
    pub name: String,
    /// Gravitational acceleration g in m/s², acting along −z.
    #[serde(default = "default_gravity")]
    pub gravity: f64,
    /// Named numbers that number fields may refer to by name.
    #[serde(default)]
    pub parameters: Parameters,
    /// The rigid plates, in file order (this order fixes the DOF order).
    pub bodies: Vec<BodyFile>,
    /// Springs and dampers between bodies, or between a body and a rail.
    pub links: Vec<LinkFile>,
    /// Named output points.
    #[serde(default)]
    pub sensors: Vec<SensorFile>,
}

/// The `parameters` map, in file order, duplicates kept so that validation
/// can point at them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Parameters(pub Vec<(String, f64)>);

impl Parameters {
    /// Whether the map has no entries.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl Serialize for Parameters {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (name, value) in &self.0 {
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for Parameters {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ParametersVisitor;
        impl<'de> Visitor<'de> for ParametersVisitor {
            type Value = Parameters;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a map from parameter names to numbers, such as { \"k_p\": 9.0e5 }")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut access: A) -> Result<Parameters, A::Error> {
                let mut entries = Vec::new();
                while let Some(entry) = access.next_entry::<String, f64>()? {
                    entries.push(entry);
                }
                Ok(Parameters(entries))
            }
        }
        deserializer.deserialize_map(ParametersVisitor)
    }
}

/// One of the three vertical degrees of freedom a plate may have.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum DofKind {
    /// w: vertical displacement of the centre of mass, up positive.
    Bounce,
    /// φx: rotation about +x (right-handed: the left side rises).
    Roll,
    /// φy: rotation about +y (right-handed: the front goes down).
    Pitch,
}

impl DofKind {
    /// All kinds in the canonical order bounce, roll, pitch.
    pub const ALL: [DofKind; 3] = [DofKind::Bounce, DofKind::Roll, DofKind::Pitch];

    /// The lower-case name used in DOF names (`body.bounce`).
    pub fn as_str(self) -> &'static str {
        match self {
            DofKind::Bounce => "bounce",
            DofKind::Roll => "roll",
            DofKind::Pitch => "pitch",
        }
    }

    /// The unit of the displacement in this DOF.
    pub fn unit(self) -> &'static str {
        match self {
            DofKind::Bounce => "m",
            DofKind::Roll | DofKind::Pitch => "rad",
        }
    }
}

impl fmt::Display for DofKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// `Body(name: …, dofs: […], mass: …, centre_of_mass: (x, y, z), …)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Body", deny_unknown_fields)]
pub struct BodyFile {
    /// Unique body name.
    pub name: String,
    /// The DOFs the body moves in; the others are held at zero.
    pub dofs: Vec<DofKind>,
    /// Mass of the base body, kg.
    pub mass: Num,
    /// (x, y, z) of the base body's centre of mass in the vehicle frame, m.
    pub centre_of_mass: (Num, Num, Num),
    /// Inertia of the base body about its own centre of mass.
    #[serde(default)]
    pub inertia: InertiaFile,
    /// Loads carried by the body, combined with it by the parallel-axis theorem.
    #[serde(default)]
    pub loads: Vec<LoadFile>,
}

/// `(jx: …, jy: …, dxy: …)`, kg·m²; each field defaults to 0.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Inertia", deny_unknown_fields)]
pub struct InertiaFile {
    /// Moment of inertia about the x axis through the centre of mass.
    #[serde(default)]
    pub jx: Num,
    /// Moment of inertia about the y axis through the centre of mass.
    #[serde(default)]
    pub jy: Num,
    /// Product of inertia `∫ (x−X)(y−Y) dm`.
    #[serde(default)]
    pub dxy: Num,
}

/// `Load(name: …, mass: …, position: (x, y, z), size: (a, b, h))`: a solid box
/// (or a point mass when `size` is omitted) carried by a body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Load", deny_unknown_fields)]
pub struct LoadFile {
    /// Name, unique within its body.
    pub name: String,
    /// Mass, kg.
    pub mass: Num,
    /// (x, y, z) of the load's centre in the vehicle frame, m.
    pub position: (Num, Num, Num),
    /// Length along x, width along y, height along z, m; (0, 0, 0) is a point mass.
    #[serde(default = "zero_size")]
    pub size: (Num, Num, Num),
}

fn zero_size() -> (Num, Num, Num) {
    (Num::Value(0.0), Num::Value(0.0), Num::Value(0.0))
}

/// `Link(name: …, at: (x, y), upper: …, lower: Body(…) | Rail(…), stiffness: …, damping: …)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Link", deny_unknown_fields)]
pub struct LinkFile {
    /// Unique link name.
    pub name: String,
    /// Plan position (x, y) in the vehicle frame, m.
    pub at: (Num, Num),
    /// Name of the body above the link.
    pub upper: String,
    /// What is below the link: another body or a rail.
    pub lower: LowerFile,
    /// Spring stiffness k, N/m; default 0.
    #[serde(default)]
    pub stiffness: Num,
    /// Viscous damping b, N·s/m; default 0.
    #[serde(default)]
    pub damping: Num,
}

/// The lower end of a link.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum LowerFile {
    /// Another body, by name.
    Body(String),
    /// A rail, whose height is the track input.
    Rail(Rail),
}

/// A rail (or, for road vehicles, a wheel track).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Rail {
    /// The rail on the y > 0 side.
    Left,
    /// The rail on the y < 0 side.
    Right,
}

impl Rail {
    /// `left` or `right`, as in the scenario file's `track` fields.
    pub fn as_str(self) -> &'static str {
        match self {
            Rail::Left => "left",
            Rail::Right => "right",
        }
    }
}

impl fmt::Display for Rail {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A named output of the model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum SensorFile {
    /// `Point(name: …, body: …, at: (x, y))`: the vertical motion of a plan
    /// point of a body (an accelerometer, say).
    Point {
        /// Unique sensor name.
        name: String,
        /// The body the point belongs to.
        body: String,
        /// Plan position (x, y) in the vehicle frame, m.
        at: (Num, Num),
    },
    /// `Relative(name: …, upper: …, lower: Body(…) | Rail(…), at: (x, y))`:
    /// the relative vertical displacement `u_upper − u_lower` at a plan
    /// point (a displacement transducer between two bodies, or between a
    /// body and its rail), with the sign of a link's deflection.
    Relative {
        /// Unique sensor name.
        name: String,
        /// The body above.
        upper: String,
        /// What is below: another body, or a rail.
        lower: LowerFile,
        /// Plan position (x, y) in the vehicle frame, m.
        at: (Num, Num),
    },
}

/// A scenario file: `Scenario(name: …, parameters: { … }, speed: …,
/// duration: …, step: …, track: (…))`. Every number may name one of the
/// scenario's own `parameters`, as a model's may name the model's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Scenario", deny_unknown_fields)]
pub struct ScenarioFile {
    /// Free-text name.
    pub name: String,
    /// Named numbers that the fields below may use by name, in file order.
    #[serde(default, skip_serializing_if = "Parameters::is_empty")]
    pub parameters: Parameters,
    /// Constant forward speed, m/s.
    pub speed: Num,
    /// Track coordinate of the vehicle-frame origin at t = 0, m.
    #[serde(default)]
    pub start: Num,
    /// Length of the record, s.
    pub duration: Num,
    /// Output sampling step, s.
    pub step: Num,
    /// The height profiles of the two rails.
    #[serde(default)]
    pub track: TrackFile,
}

/// `(left: […], right: […])`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Track", deny_unknown_fields)]
pub struct TrackFile {
    /// Elements of the left rail's profile; they add up.
    #[serde(default)]
    pub left: Vec<ProfileElement<Num>>,
    /// Elements of the right rail's profile; they add up.
    #[serde(default)]
    pub right: Vec<ProfileElement<Num>>,
}

/// One element of a rail's height profile h(s), s the track coordinate:
/// with numbers `N` as written in a file ([`Num`]: a number or a
/// parameter's name) or as resolved (`f64`, the default).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ProfileElement<N = f64> {
    /// Rises linearly from 0 at `start` to `height` at `start + length`, then
    /// drops to 0 at once.
    Wedge {
        /// Track coordinate where the rise begins, m.
        start: N,
        /// Length of the rise, m.
        length: N,
        /// Height at the top, m.
        height: N,
    },
    /// Rises linearly from 0 at `start` to `height` at `start + length` and stays.
    Ramp {
        /// Track coordinate where the rise begins, m.
        start: N,
        /// Length of the rise, m.
        length: N,
        /// Height reached, m.
        height: N,
    },
    /// Jumps by `height` at `at` and stays.
    Step {
        /// Track coordinate of the jump, m.
        at: N,
        /// Size of the jump, m.
        height: N,
    },
    /// Piecewise linear through the points (s, h); 0 before the first point,
    /// the last value after the last; a repeated s is a jump.
    Profile(Vec<(N, N)>),
    /// A measured profile read from a CSV file of distance s (m) and height
    /// h (m), an optional header row, s non-decreasing (a repeated s a
    /// jump); the path is relative to the scenario file. Read, it is the
    /// `Profile` of the same points.
    ProfileFile {
        /// The CSV file, relative to the scenario file's directory.
        path: String,
    },
}

impl<N> ProfileElement<N> {
    /// The element's variant name, as written in the file.
    pub fn kind(&self) -> &'static str {
        match self {
            ProfileElement::Wedge { .. } => "Wedge",
            ProfileElement::Ramp { .. } => "Ramp",
            ProfileElement::Step { .. } => "Step",
            ProfileElement::Profile(_) => "Profile",
            ProfileElement::ProfileFile { .. } => "ProfileFile",
        }
    }
}

/// The RON options both files are read with.
pub(crate) fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// Writes a file type back as RON, in the same shape the files are written in.
pub fn to_ron<T: Serialize>(value: &T) -> String {
    let config = ron::ser::PrettyConfig::new().struct_names(true);
    // Serialising these plain data types cannot fail: every map key is a
    // string and every number is an f64.
    ron_options()
        .to_string_pretty(value, config)
        .unwrap_or_else(|error| panic!("serialising a file type to RON failed: {error}"))
}
