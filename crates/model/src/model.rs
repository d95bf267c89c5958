//! The validated model: names resolved to indices, parameters to values,
//! every number checked, and each body's combined mass properties.

use std::collections::{HashMap, HashSet};

use crate::error::{Location, ModelError, ModelErrors, NameKind, Problem, Warning};
use crate::file::{
    BodyFile, DofKind, LinkFile, LowerFile, ModelFile, Parameters, Rail, SensorFile, ron_options,
};
use crate::locate::{Path, Seg, SpanTree};
use crate::mass::MassProperties;
use crate::number::Num;
use crate::rules::{BodyValue, LinkValue};

/// The largest magnitude of any number in a model or scenario file (SI
/// units). A 9-DOF determinant multiplies nine masses or stiffnesses: with
/// numbers up to 10¹⁵ and down to 10⁻¹², such products stay inside f64
/// (10³⁰⁸) for models of up to about twenty DOFs, and no realistic vehicle
/// (10⁵ kg, 10⁹ N/m, millimetres) comes near either end.
pub const LARGEST_MAGNITUDE: f64 = 1e15;

/// The smallest magnitude of a nonzero number (see [`LARGEST_MAGNITUDE`]).
pub const SMALLEST_MAGNITUDE: f64 = 1e-12;

/// The first part of each derived symbol of a body, as the symbolic
/// formulas name its combined mass properties: mass, centre x, y, z, roll
/// and pitch inertia, product of inertia.
pub const DERIVED_SYMBOL_PREFIXES: [&str; 7] = ["m", "X", "Y", "Z", "Jx", "Jy", "Dxy"];

/// The symbol of a body's derived quantity (`prefix` one of
/// [`DERIVED_SYMBOL_PREFIXES`]): `m_<body>`, each character of the body's
/// name that cannot be in an identifier replaced by `_`. Validation
/// refuses a model in which two such symbols, or one and a parameter, share
/// a name, so every symbol names one thing.
pub fn derived_symbol(prefix: &str, body: &str) -> String {
    let body: String =
        body.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    format!("{prefix}_{body}")
}

/// A number of the model together with where it came from, so that the
/// symbolic assembly can show it by name and sweeps can vary it.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    /// The value (the parameter's value where one is named).
    pub value: f64,
    /// The parameter it was written as, if any.
    pub parameter: Option<String>,
}

impl Quantity {
    /// A literal number.
    pub fn literal(value: f64) -> Self {
        Quantity { value, parameter: None }
    }
}

/// A named number of the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// Its name.
    pub name: String,
    /// Its value.
    pub value: f64,
}

/// The base body of a plate, as written, before loads are added.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseBody {
    /// Mass, kg.
    pub mass: Quantity,
    /// Centre of mass (x, y, z), m.
    pub centre_of_mass: [Quantity; 3],
    /// Jx about its own centre of mass, kg·m².
    pub jx: Quantity,
    /// Jy about its own centre of mass, kg·m².
    pub jy: Quantity,
    /// Dxy about its own centre of mass, kg·m².
    pub dxy: Quantity,
}

/// A load carried by a body: a solid box or a point mass.
#[derive(Clone, Debug, PartialEq)]
pub struct Load {
    /// Name, unique within the body.
    pub name: String,
    /// Mass, kg.
    pub mass: Quantity,
    /// Centre (x, y, z), m.
    pub position: [Quantity; 3],
    /// Edge lengths (along x, y, z), m.
    pub size: [Quantity; 3],
}

impl Load {
    /// The load's own mass properties (a solid box about its centre).
    pub fn mass_properties(&self) -> MassProperties {
        MassProperties::solid_box(
            self.mass.value,
            self.position.clone().map(|q| q.value),
            self.size.clone().map(|q| q.value),
        )
    }
}

/// Which of bounce, roll and pitch a body moves in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DofSet {
    /// Vertical displacement of the centre of mass.
    pub bounce: bool,
    /// Rotation about x.
    pub roll: bool,
    /// Rotation about y.
    pub pitch: bool,
}

impl DofSet {
    /// Whether the set contains `kind`.
    pub fn contains(self, kind: DofKind) -> bool {
        match kind {
            DofKind::Bounce => self.bounce,
            DofKind::Roll => self.roll,
            DofKind::Pitch => self.pitch,
        }
    }

    /// The kinds in the set, in the canonical order bounce, roll, pitch.
    pub fn kinds(self) -> impl Iterator<Item = DofKind> {
        DofKind::ALL.into_iter().filter(move |&kind| self.contains(kind))
    }
}

/// A rigid plate.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Unique name.
    pub name: String,
    /// Its degrees of freedom.
    pub dofs: DofSet,
    /// The base body as written.
    pub base: BaseBody,
    /// Its loads as written.
    pub loads: Vec<Load>,
    /// Base and loads combined (parallel-axis theorem).
    pub mass_properties: MassProperties,
}

/// What a link's lower end is attached to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinkEnd {
    /// A body, by index into [`Model::bodies`].
    Body(usize),
    /// A rail: the link carries a track input.
    Rail(Rail),
}

/// A vertical spring and/or viscous damper.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// Unique name.
    pub name: String,
    /// Plan position (x, y), m.
    pub at: [Quantity; 2],
    /// The upper body, by index into [`Model::bodies`].
    pub upper: usize,
    /// The lower end.
    pub lower: LinkEnd,
    /// Stiffness k, N/m.
    pub stiffness: Quantity,
    /// Damping b, N·s/m.
    pub damping: Quantity,
    /// On a rail: its input column, the index among [`Model::rail_links`]
    /// (the columns of Ke and Be); `None` between two bodies.
    pub input: Option<usize>,
}

impl Link {
    /// The rail under the link, if it stands on one.
    pub fn rail(&self) -> Option<Rail> {
        match self.lower {
            LinkEnd::Rail(rail) => Some(rail),
            LinkEnd::Body(_) => None,
        }
    }
}

/// A named point of a body whose vertical motion is an output: absolute
/// (`Point`), or relative to what is below it (`Relative`).
#[derive(Clone, Debug, PartialEq)]
pub struct Sensor {
    /// Unique name.
    pub name: String,
    /// The body, by index into [`Model::bodies`] (a relative sensor's
    /// upper body).
    pub body: usize,
    /// Plan position (x, y), m.
    pub at: [Quantity; 2],
    /// A relative sensor's lower end: the output is `u_body − u_lower` at
    /// `at`. A rail stands for its height under the rail link of that rail
    /// at the same x (validation requires one). `None` for a point.
    pub lower: Option<LinkEnd>,
}

/// One generalised coordinate: a body and one of its DOF kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dof {
    /// The body, by index into [`Model::bodies`].
    pub body: usize,
    /// Bounce, roll or pitch.
    pub kind: DofKind,
}

/// A validated model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// Free-text name.
    pub name: String,
    /// g, m/s².
    pub gravity: f64,
    /// Named numbers, in file order.
    pub parameters: Vec<Parameter>,
    /// Bodies, in file order.
    pub bodies: Vec<Body>,
    /// Links, in file order.
    pub links: Vec<Link>,
    /// Sensors, in file order.
    pub sensors: Vec<Sensor>,
    /// The generalised coordinates: by body (file order), then bounce, roll, pitch.
    pub dofs: Vec<Dof>,
    /// The links that stand on a rail, by index into `links`, in file
    /// order: the inputs (each link's [`Link::input`] is its place here).
    pub inputs: Vec<usize>,
}

impl Model {
    /// Parses and validates a model file. `file` is the name used in error
    /// messages; `text` its contents. On success also returns warnings
    /// (allowed but suspicious input, such as an unused parameter).
    pub fn from_ron(file: &str, text: &str) -> Result<(Model, Vec<Warning>), ModelErrors> {
        let raw = ModelFile::from_ron(file, text)?;
        let mut checker = Checker::new(file, text);
        let too_large = crate::limits::model_limits(&raw);
        if !too_large.is_empty() {
            for (path, problem) in too_large {
                checker.error(&path, problem);
            }
            return Err(checker.into_errors());
        }
        let model = checker.model(&raw);
        checker.finish(model)
    }

    /// The DOF names, `<body>.<dof>`, in DOF order.
    pub fn dof_names(&self) -> Vec<String> {
        self.dofs.iter().map(|dof| self.dof_name(*dof)).collect()
    }

    /// The name `<body>.<dof>` of one DOF.
    pub fn dof_name(&self, dof: Dof) -> String {
        format!("{}.{}", self.bodies[dof.body].name, dof.kind)
    }

    /// Indices of the links that stand on a rail, in file order: the input
    /// channels (columns of Ke and Be).
    pub fn rail_links(&self) -> Vec<usize> {
        self.inputs.clone()
    }

    /// The index of the body called `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|body| body.name == name)
    }

    /// The total mass of all bodies, kg.
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|body| body.mass_properties.mass).sum()
    }
}

impl ModelFile {
    /// Parses a model file without validating it.
    pub fn from_ron(file: &str, text: &str) -> Result<ModelFile, ModelErrors> {
        parse(file, text)
    }
}

/// How many unknown fields one parse reports before it stops looking.
const UNKNOWN_FIELDS_REPORTED: usize = 100;

/// Parses RON into a file type, turning `ron`'s error into a located one.
///
/// serde stops at the first unknown field. To report every misspelt field
/// at once (what `check` promises), each is blanked out of a copy of the
/// text, byte for byte so that later positions stay those of the file, and
/// the copy parsed again. A field that is then missing is the misspelt
/// one, so that error is not reported twice; any other problem found after
/// the unknown fields is reported with them.
pub(crate) fn parse<T: serde::de::DeserializeOwned>(file: &str, text: &str) -> Result<T, ModelErrors> {
    let mut unknown: Vec<ModelError> = Vec::new();
    let mut blanked: Option<String> = None;
    loop {
        let current = blanked.as_deref().unwrap_or(text);
        let error = match ron_options().from_str::<T>(current) {
            Ok(value) if unknown.is_empty() => return Ok(value),
            Ok(_) => return Err(ModelErrors(unknown)),
            Err(error) => error,
        };
        let location = Location::from_line_column(current, error.span.start.line, error.span.start.col);
        // Positions are the same bytes in the copy and the file; lines and
        // columns are worked out again in the file's own text.
        let location = Location::from_span(text, location.span);
        if let ron::Error::NoSuchStructField { expected, found, outer } = &error.code {
            // ron points at the start of the field's name: underline all of it.
            let start = location.span.start;
            let mut location = location;
            if current[start..].starts_with(found.as_str()) {
                location = Location::from_span(text, start..start + found.len());
            }
            let problem = Problem::UnknownField { field: found.clone(), container: outer.clone(), expected };
            unknown.push(ModelError { file: file.to_owned(), location, problem });
            let extent = crate::locate::field_extent(current, start);
            match extent {
                Some(extent) if unknown.len() < UNKNOWN_FIELDS_REPORTED => {
                    let mut copy = current.as_bytes().to_vec();
                    for byte in &mut copy[extent] {
                        if *byte != b'\n' {
                            *byte = b' ';
                        }
                    }
                    // Only whole characters were blanked (the field starts at
                    // a name and ends after a value), so the copy is UTF-8.
                    blanked = Some(String::from_utf8(copy).expect("blanked whole characters"));
                    continue;
                }
                _ => return Err(ModelErrors(unknown)),
            }
        }
        if !unknown.is_empty() {
            if !matches!(error.code, ron::Error::MissingStructField { .. }) {
                unknown.extend(located_parse_error(file, text, current, &error, location).0);
            }
            return Err(ModelErrors(unknown));
        }
        return Err(located_parse_error(file, text, current, &error, location));
    }
}

/// A parse error other than an unknown field, located and explained.
fn located_parse_error(
    file: &str,
    text: &str,
    current: &str,
    error: &ron::error::SpannedError,
    location: Location,
) -> ModelErrors {
    // A model where a scenario goes, or the other way round: say which
    // file is which. Regression: a bare "Expected struct `Model` but
    // found `Scenario`" for arguments given in the wrong order.
    if let ron::Error::ExpectedDifferentStructName { expected, found } = &error.code
        && matches!((*expected, found.as_str()), ("Model", "Scenario") | ("Scenario", "Model"))
    {
        let problem = Problem::WrongFileKind { expected, found: found.clone() };
        return ModelErrors(vec![ModelError { file: file.to_owned(), location, problem }]);
    }
    // A string where a number goes: a number in quotes, or a name where
    // no name is allowed (gravity, a parameter's value, a scenario).
    if matches!(error.code, ron::Error::ExpectedFloat | ron::Error::ExpectedInteger)
        && let Some((literal, span)) = string_literal_at(text, location.span.start)
    {
        let problem = if literal.trim().parse::<f64>().is_ok_and(f64::is_finite) {
            Problem::QuotedNumber { text: literal }
        } else {
            Problem::NameWhereNumber { name: literal, key: key_before(text, location.span.start) }
        };
        let location = Location::from_span(text, span);
        return ModelErrors(vec![ModelError { file: file.to_owned(), location, problem }]);
    }
    // An error where nothing but white space follows is the file ending
    // in the middle of a value: say so rather than what token ron wanted.
    let end = Location::from_line_column(current, error.span.end.line, error.span.end.col);
    let problem = if end.span.start >= text.trim_end().len() {
        Problem::Truncated { message: error.code.to_string() }
    } else {
        Problem::Syntax { message: error.code.to_string() }
    };
    ModelErrors(vec![ModelError { file: file.to_owned(), location, problem }])
}

/// The string literal at byte `start` of `text` or after white space there
/// (no escapes: names and numbers have none), and its span with the quotes.
fn string_literal_at(text: &str, start: usize) -> Option<(String, std::ops::Range<usize>)> {
    // ron points at the white space before the value.
    let after = text.get(start..)?;
    let start = start + (after.len() - after.trim_start().len());
    let rest = text[start..].strip_prefix('"')?;
    let end = rest.find(['"', '\n'])?;
    rest[end..].starts_with('"').then(|| (rest[..end].to_owned(), start..start + end + 2))
}

/// The key written before the value at byte `start`: `gravity` in
/// `gravity: "g"`, `"k"` (quotes kept) in a map's `"k": "m"`.
fn key_before(text: &str, start: usize) -> Option<String> {
    let before = text.get(..start)?.trim_end().strip_suffix(':')?.trim_end();
    if let Some(quoted) = before.strip_suffix('"') {
        let open = quoted.rfind('"')?;
        return Some(format!("\"{}\"", &quoted[open + 1..]));
    }
    let key: String = before
        .chars()
        .rev()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    (!key.is_empty()).then_some(key)
}

/// What is wrong with the inertia `props` of body `name` for its DOFs
/// (`whose`: "with its loads", or "its own, without its loads"): Jx where it
/// rolls and Jy where it pitches must be positive, and Jx·Jy above Dxy²
/// where it does both. The one rule for a file's bodies and a sweep's.
pub(crate) fn inertia_problems(
    name: &str,
    dofs: DofSet,
    props: &MassProperties,
    whose: &str,
) -> Vec<Problem> {
    let mut problems = Vec::new();
    let (jx, jy, dxy) = (props.jx, props.jy, props.dxy);
    if dofs.roll && jx.is_finite() && jx <= 0.0 {
        problems.push(Problem::NotPositive {
            what: format!("Jx of body `{name}` ({whose}; it rolls)"),
            value: jx,
            unit: " kg·m²",
        });
    }
    if dofs.pitch && jy.is_finite() && jy <= 0.0 {
        problems.push(Problem::NotPositive {
            what: format!("Jy of body `{name}` ({whose}; it pitches)"),
            value: jy,
            unit: " kg·m²",
        });
    }
    if dofs.roll && dofs.pitch && jx > 0.0 && jy > 0.0 && jx * jy <= dxy * dxy {
        problems.push(Problem::InertiaNotPositiveDefinite {
            body: name.to_owned(),
            jx,
            jy,
            dxy,
            product: jx * jy,
            dxy_squared: dxy * dxy,
        });
    }
    problems
}

/// A body's mass, jx and jy as the value rules take them.
pub(crate) fn body_values(base: &BaseBody) -> [f64; 3] {
    [base.mass.value, base.jx.value, base.jy.value]
}

/// A body's loads as the value rules take them.
pub(crate) fn load_values(loads: &[Load]) -> Vec<crate::rules::LoadValues<'_>> {
    loads
        .iter()
        .map(|load| (load.name.as_str(), load.mass.value, load.size.clone().map(|q| q.value)))
        .collect()
}

/// Collects the problems of one file, each with its location.
pub(crate) struct Checker<'a> {
    file: &'a str,
    text: &'a str,
    tree: SpanTree,
    errors: Vec<ModelError>,
    warnings: Vec<Warning>,
    parameters: Vec<Parameter>,
    used_parameters: HashSet<String>,
    /// Every name given so far and its kind: names are unique across all
    /// kinds (channels, CSV columns and formulas are named by them).
    names: std::collections::HashMap<String, NameKind>,
    /// Each body's index by name (the first of a repeated name), so that a
    /// reference costs the same however many bodies there are.
    body_lookup: std::collections::HashMap<String, usize>,
}

impl<'a> Checker<'a> {
    pub(crate) fn new(file: &'a str, text: &'a str) -> Self {
        Checker {
            file,
            text,
            tree: SpanTree::new(text),
            names: std::collections::HashMap::new(),
            body_lookup: std::collections::HashMap::new(),
            errors: Vec::new(),
            warnings: Vec::new(),
            parameters: Vec::new(),
            used_parameters: HashSet::new(),
        }
    }

    pub(crate) fn file(&self) -> &str {
        self.file
    }

    pub(crate) fn location(&self, path: &[Seg]) -> Location {
        Location::from_span(self.text, self.tree.span(path))
    }

    pub(crate) fn error(&mut self, path: &[Seg], problem: Problem) {
        let location = self.location(path);
        self.errors.push(ModelError { file: self.file.to_owned(), location, problem });
    }

    /// A problem in another file (a `ProfileFile`'s CSV), located in it.
    pub(crate) fn error_in(
        &mut self,
        file: &str,
        text: &str,
        span: std::ops::Range<usize>,
        problem: Problem,
    ) {
        self.errors.push(ModelError {
            file: file.to_owned(),
            location: Location::from_span(text, span),
            problem,
        });
    }

    pub(crate) fn warn(&mut self, path: &[Seg], message: String) {
        let location = self.location(path);
        self.warnings.push(Warning { file: self.file.to_owned(), location, message });
    }

    /// The errors found so far, for a check that stops early.
    pub(crate) fn into_errors(self) -> ModelErrors {
        ModelErrors(self.errors)
    }

    pub(crate) fn finish<T>(self, value: T) -> Result<(T, Vec<Warning>), ModelErrors> {
        if self.errors.is_empty() { Ok((value, self.warnings)) } else { Err(ModelErrors(self.errors)) }
    }

    /// Checks that a number read from the file is finite and of a magnitude
    /// railmodal computes with; returns it or NaN (NaN marks "already
    /// reported": later checks skip it).
    pub(crate) fn finite(&mut self, path: &[Seg], value: f64, what: impl FnOnce() -> String) -> f64 {
        match crate::rules::magnitude(value, what) {
            Some(problem) => {
                self.error(path, problem);
                f64::NAN
            }
            None => value,
        }
    }

    pub(crate) fn positive(
        &mut self,
        path: &[Seg],
        value: f64,
        what: impl FnOnce() -> String,
        unit: &'static str,
    ) {
        if let Some(problem) = crate::rules::positive(value, what, unit) {
            self.error(path, problem);
        }
    }

    pub(crate) fn non_negative(
        &mut self,
        path: &[Seg],
        value: f64,
        what: impl FnOnce() -> String,
        unit: &'static str,
    ) {
        if let Some(problem) = crate::rules::non_negative(value, what, unit) {
            self.error(path, problem);
        }
    }

    /// A coordinate: as [`Checker::quantity`], but a finite literal below
    /// the smallest magnitude is taken as written: a generated file's
    /// −5.55·10⁻¹⁷ m is zero with rounding, and a coordinate that small
    /// multiplies nothing into overflow or underflow that matters.
    fn coordinate(&mut self, path: &[Seg], num: &Num, what: impl FnOnce() -> String) -> Quantity {
        match num {
            Num::Value(value) if value.is_finite() && value.abs() < SMALLEST_MAGNITUDE => {
                Quantity::literal(*value)
            }
            _ => self.quantity(path, num, what),
        }
    }

    /// A file's `parameters: { … }` (a model's or a scenario's): each name
    /// valid and unique, each value finite; the first of a repeated name is
    /// the one used.
    pub(crate) fn read_parameters(&mut self, raw: &Parameters) {
        let mut seen = HashSet::new();
        for (index, (name, value)) in raw.0.iter().enumerate() {
            let key_path = [Seg::Field("parameters"), Seg::Key(index)];
            self.name(&key_path, NameKind::Parameter, name, &mut seen);
            let value_path = [Seg::Field("parameters"), Seg::Value(index)];
            let value = self.finite(&value_path, *value, || format!("parameter `{name}`"));
            if !self.parameters.iter().any(|p| &p.name == name) {
                self.parameters.push(Parameter { name: name.clone(), value });
            }
        }
    }

    /// The parameters read so far ([`Checker::read_parameters`]).
    pub(crate) fn parameters(&self) -> &[Parameter] {
        &self.parameters
    }

    /// A warning at every parameter no number used.
    pub(crate) fn warn_unused_parameters(&mut self, raw: &Parameters) {
        for (index, (name, _)) in raw.0.iter().enumerate() {
            if !self.used_parameters.contains(name) {
                self.warn(
                    &[Seg::Field("parameters"), Seg::Key(index)],
                    format!("parameter `{name}` is defined but never used"),
                );
            }
        }
    }

    /// A number as written, or the value of the parameter it names; `None`
    /// after an unknown name (reported). The caller checks the value.
    pub(crate) fn named(&mut self, path: &[Seg], num: &Num) -> Option<f64> {
        match num {
            Num::Value(value) => Some(*value),
            Num::Parameter(_) => Some(self.quantity(path, num, String::new).value).filter(|v| !v.is_nan()),
        }
    }

    /// The value of a number field, written or named
    /// ([`Checker::quantity`]); NaN after an error.
    pub(crate) fn number(&mut self, path: &[Seg], num: &Num, what: impl FnOnce() -> String) -> f64 {
        self.quantity(path, num, what).value
    }

    fn quantity(&mut self, path: &[Seg], num: &Num, what: impl FnOnce() -> String) -> Quantity {
        match num {
            Num::Value(value) => Quantity::literal(self.finite(path, *value, what)),
            Num::Parameter(name) => match self.parameters.iter().find(|p| &p.name == name) {
                Some(parameter) => {
                    let value = parameter.value;
                    self.used_parameters.insert(name.clone());
                    Quantity { value, parameter: Some(name.clone()) }
                }
                None => {
                    let known = self.parameters.iter().map(|p| p.name.clone()).collect();
                    self.error(path, Problem::UnknownParameter { name: name.clone(), known });
                    Quantity { value: f64::NAN, parameter: Some(name.clone()) }
                }
            },
        }
    }

    /// Every derived symbol of a body ([`derived_symbol`]) names one thing:
    /// not a parameter (located at the parameter) and not another body's
    /// symbol (bodies `a-1` and `a_1`, located at the second). Regression:
    /// `template model` passed `check` with a parameter `m_body` for body
    /// `body`, and `matrices --symbolic` refused it.
    fn derived_symbols(&mut self, raw: &ModelFile) {
        let mut owners: HashMap<String, usize> = HashMap::new();
        for (index, body) in raw.bodies.iter().enumerate() {
            for prefix in DERIVED_SYMBOL_PREFIXES {
                let symbol = derived_symbol(prefix, &body.name);
                if let Some(parameter) = raw.parameters.0.iter().position(|(name, _)| *name == symbol) {
                    self.error(
                        &[Seg::Field("parameters"), Seg::Key(parameter)],
                        Problem::DerivedSymbolClash {
                            symbol: symbol.clone(),
                            body: body.name.clone(),
                            other: None,
                        },
                    );
                }
                match owners.get(&symbol) {
                    Some(&first) if raw.bodies[first].name != body.name => {
                        self.error(
                            &[Seg::Field("bodies"), Seg::Index(index), Seg::Field("name")],
                            Problem::DerivedSymbolClash {
                                symbol,
                                body: body.name.clone(),
                                other: Some(raw.bodies[first].name.clone()),
                            },
                        );
                        break;
                    }
                    Some(_) => {}
                    None => {
                        owners.insert(symbol, index);
                    }
                }
            }
        }
    }

    fn name(&mut self, path: &[Seg], kind: NameKind, name: &str, seen: &mut HashSet<String>) {
        if let Some(reason) = kind.invalid_reason(name) {
            self.error(path, Problem::InvalidName { kind, name: name.to_owned(), reason });
        }
        if name == "t" {
            self.error(path, Problem::ReservedName { kind, name: name.to_owned() });
        }
        if !seen.insert(name.to_owned()) {
            self.error(path, Problem::DuplicateName { kind, name: name.to_owned() });
        } else if let Some(&other) = self.names.get(name) {
            // The same kind here is a load of another body.
            let problem = if other == kind {
                Problem::DuplicateName { kind, name: name.to_owned() }
            } else {
                Problem::NameClash { kind, name: name.to_owned(), other }
            };
            self.error(path, problem);
        } else {
            self.names.insert(name.to_owned(), kind);
        }
    }

    /// A free-text name (a model's or scenario's `name`) goes into table
    /// headings, LaTeX comments and terminals: no control characters (a
    /// newline would end a LaTeX comment, an escape sequence would drive
    /// the terminal) and no bidirectional controls (which make a terminal
    /// or an editor show the text after them reordered).
    pub(crate) fn free_text(&mut self, path: &[Seg], what: &'static str, text: &str) {
        if let Some(character) = text.chars().find(|&c| crate::is_hidden_control(c)) {
            self.error(path, Problem::ControlCharacter { what, code: u32::from(character) });
        }
    }

    fn model(&mut self, raw: &ModelFile) -> Model {
        self.free_text(&[Seg::Field("name")], "the model's name", &raw.name);
        let gravity = self.finite(&[Seg::Field("gravity")], raw.gravity, || "gravity".to_owned());
        self.non_negative(
            &[Seg::Field("gravity")],
            gravity,
            || "gravity g (it acts along −z)".to_owned(),
            " m/s²",
        );

        self.read_parameters(&raw.parameters);

        let mut seen = HashSet::new();
        for (index, body) in raw.bodies.iter().enumerate() {
            self.name(
                &[Seg::Field("bodies"), Seg::Index(index), Seg::Field("name")],
                NameKind::Body,
                &body.name,
                &mut seen,
            );
        }
        self.derived_symbols(raw);
        let body_names: Vec<String> = raw.bodies.iter().map(|body| body.name.clone()).collect();
        for (index, name) in body_names.iter().enumerate() {
            self.body_lookup.entry(name.clone()).or_insert(index);
        }
        let bodies: Vec<Body> =
            raw.bodies.iter().enumerate().map(|(index, body)| self.body(index, body)).collect();

        let mut seen = HashSet::new();
        let mut links: Vec<Link> = raw
            .links
            .iter()
            .enumerate()
            .map(|(index, link)| self.link(index, link, &body_names, &mut seen))
            .collect();
        let mut inputs = Vec::new();
        for (index, link) in links.iter_mut().enumerate().filter(|(_, link)| link.rail().is_some()) {
            link.input = Some(inputs.len());
            inputs.push(index);
        }

        let mut seen = HashSet::new();
        let sensors = raw
            .sensors
            .iter()
            .enumerate()
            .map(|(index, sensor)| self.sensor(index, sensor, &body_names, &links, &mut seen))
            .collect();

        self.warn_unused_parameters(&raw.parameters);

        let dofs = bodies
            .iter()
            .enumerate()
            .flat_map(|(index, body)| body.dofs.kinds().map(move |kind| Dof { body: index, kind }))
            .collect();
        Model {
            name: raw.name.clone(),
            gravity,
            parameters: self.parameters.clone(),
            bodies,
            links,
            sensors,
            dofs,
            inputs,
        }
    }

    fn point3(
        &mut self,
        path: &[Seg],
        point: &(Num, Num, Num),
        what: &dyn Fn(&str) -> String,
    ) -> [Quantity; 3] {
        let mut at = |index: usize, num: &Num, axis: &str| {
            let mut path = path.to_vec();
            path.push(Seg::Index(index));
            self.coordinate(&path, num, || what(axis))
        };
        [at(0, &point.0, "x"), at(1, &point.1, "y"), at(2, &point.2, "z")]
    }

    fn point2(&mut self, path: &[Seg], point: &(Num, Num), what: &dyn Fn(&str) -> String) -> [Quantity; 2] {
        let mut at = |index: usize, num: &Num, axis: &str| {
            let mut path = path.to_vec();
            path.push(Seg::Index(index));
            self.coordinate(&path, num, || what(axis))
        };
        [at(0, &point.0, "x"), at(1, &point.1, "y")]
    }

    fn body(&mut self, index: usize, raw: &BodyFile) -> Body {
        let here = |field: &'static str| vec![Seg::Field("bodies"), Seg::Index(index), Seg::Field(field)];
        let name = &raw.name;

        let mut dofs = DofSet { bounce: false, roll: false, pitch: false };
        if raw.dofs.is_empty() {
            self.error(&here("dofs"), Problem::EmptyDofs { body: name.clone() });
        }
        for (position, &kind) in raw.dofs.iter().enumerate() {
            if dofs.contains(kind) {
                let mut path = here("dofs");
                path.push(Seg::Index(position));
                self.error(&path, Problem::DuplicateDof { body: name.clone(), dof: kind.as_str() });
            }
            match kind {
                DofKind::Bounce => dofs.bounce = true,
                DofKind::Roll => dofs.roll = true,
                DofKind::Pitch => dofs.pitch = true,
            }
        }

        let mass = self.quantity(&here("mass"), &raw.mass, || format!("mass of body `{name}`"));
        let centre_of_mass = self.point3(&here("centre_of_mass"), &raw.centre_of_mass, &|axis| {
            format!("centre of mass {axis} of body `{name}`")
        });
        let inertia = |field: &'static str| {
            let mut path = here("inertia");
            path.push(Seg::Field(field));
            path
        };
        let jx = self.quantity(&inertia("jx"), &raw.inertia.jx, || format!("jx of body `{name}`"));
        let jy = self.quantity(&inertia("jy"), &raw.inertia.jy, || format!("jy of body `{name}`"));
        let dxy = self.quantity(&inertia("dxy"), &raw.inertia.dxy, || format!("dxy of body `{name}`"));
        let base = BaseBody { mass, centre_of_mass, jx, jy, dxy };

        let mut seen = HashSet::new();
        let mut loads = Vec::new();
        for (load_index, load) in raw.loads.iter().enumerate() {
            let at = |field: &'static str| {
                let mut path = here("loads");
                path.extend([Seg::Index(load_index), Seg::Field(field)]);
                path
            };
            let load_name = &load.name;
            self.name(&at("name"), NameKind::Load, load_name, &mut seen);
            let describe = |what: &str| format!("{what} of load `{load_name}` on body `{name}`");
            let mass = self.quantity(&at("mass"), &load.mass, || describe("mass"));
            let position =
                self.point3(&at("position"), &load.position, &|axis| describe(&format!("position {axis}")));
            let size = self.point3(&at("size"), &load.size, &|axis| describe(&format!("size along {axis}")));
            loads.push(Load { name: load_name.clone(), mass, position, size });
        }
        for (value, problem) in crate::rules::body_problems(name, body_values(&base), &load_values(&loads)) {
            let path = match value {
                BodyValue::Mass => here("mass"),
                BodyValue::Jx => inertia("jx"),
                BodyValue::Jy => inertia("jy"),
                BodyValue::LoadMass(load) => {
                    let mut path = here("loads");
                    path.extend([Seg::Index(load), Seg::Field("mass")]);
                    path
                }
                BodyValue::LoadSize(load, axis) => {
                    let mut path = here("loads");
                    path.extend([Seg::Index(load), Seg::Field("size"), Seg::Index(axis)]);
                    path
                }
            };
            self.error(&path, problem);
        }

        let values_ok = base.mass.value > 0.0
            && loads.iter().all(|load| load.mass.value > 0.0)
            && [&base.jx, &base.jy, &base.dxy].iter().all(|q| q.value.is_finite())
            && base.centre_of_mass.iter().all(|q| q.value.is_finite())
            && loads.iter().all(|load| load.position.iter().chain(&load.size).all(|q| q.value.is_finite()));
        let mass_properties = if values_ok {
            let mut parts = vec![MassProperties {
                mass: base.mass.value,
                centre_of_mass: base.centre_of_mass.clone().map(|q| q.value),
                jx: base.jx.value,
                jy: base.jy.value,
                dxy: base.dxy.value,
            }];
            // The base's own inertia must be physical too: loads can make
            // an impossible base (Dxy² > Jx·Jy) look positive definite.
            if !loads.is_empty() {
                self.inertia(&here("inertia"), name, dofs, &parts[0], "its own, without its loads");
            }
            parts.extend(loads.iter().map(Load::mass_properties));
            let combined = MassProperties::combine(&parts);
            self.inertia(&here("inertia"), name, dofs, &combined, "with its loads");
            combined
        } else {
            MassProperties {
                mass: f64::NAN,
                centre_of_mass: [f64::NAN; 3],
                jx: f64::NAN,
                jy: f64::NAN,
                dxy: f64::NAN,
            }
        };

        Body { name: name.clone(), dofs, base, loads, mass_properties }
    }

    /// Checks the inertia `combined` of body `name` (`whose`: "with its
    /// loads", or the base's own) for the DOFs it has.
    fn inertia(&mut self, path: &Path, name: &str, dofs: DofSet, combined: &MassProperties, whose: &str) {
        for problem in inertia_problems(name, dofs, combined, whose) {
            self.error(path, problem);
        }
    }

    fn body_ref(&mut self, path: &[Seg], name: &str, role: String, bodies: &[String]) -> Option<usize> {
        let found = self.body_lookup.get(name).copied();
        if found.is_none() {
            let mut known = bodies.to_vec();
            known.dedup();
            self.error(path, Problem::UnknownBody { name: name.to_owned(), role, known });
        }
        found
    }

    fn link(&mut self, index: usize, raw: &LinkFile, bodies: &[String], seen: &mut HashSet<String>) -> Link {
        let here = |field: &'static str| vec![Seg::Field("links"), Seg::Index(index), Seg::Field(field)];
        let name = &raw.name;
        self.name(&here("name"), NameKind::Link, name, seen);
        let at = self.point2(&here("at"), &raw.at, &|axis| format!("position {axis} of link `{name}`"));
        let upper = self.body_ref(&here("upper"), &raw.upper, format!("upper body of link `{name}`"), bodies);
        let lower = match &raw.lower {
            LowerFile::Rail(rail) => Some(LinkEnd::Rail(*rail)),
            LowerFile::Body(body) => {
                let mut path = here("lower");
                path.push(Seg::Index(0));
                let lower = self.body_ref(&path, body, format!("lower body of link `{name}`"), bodies);
                if lower.is_some() && lower == upper {
                    self.error(&here("lower"), Problem::SelfLink { link: name.clone(), body: body.clone() });
                }
                lower.map(LinkEnd::Body)
            }
        };
        let stiffness =
            self.quantity(&here("stiffness"), &raw.stiffness, || format!("stiffness of link `{name}`"));
        let damping = self.quantity(&here("damping"), &raw.damping, || format!("damping of link `{name}`"));
        for (value, problem) in crate::rules::link_problems(name, stiffness.value, damping.value) {
            let field = match value {
                LinkValue::Stiffness => "stiffness",
                LinkValue::Damping => "damping",
                LinkValue::Whole => "name",
            };
            self.error(&here(field), problem);
        }
        Link {
            name: name.clone(),
            at,
            upper: upper.unwrap_or(0),
            lower: lower.unwrap_or(LinkEnd::Rail(Rail::Left)),
            stiffness,
            damping,
            input: None,
        }
    }

    fn sensor(
        &mut self,
        index: usize,
        raw: &SensorFile,
        bodies: &[String],
        links: &[Link],
        seen: &mut HashSet<String>,
    ) -> Sensor {
        let here = |field: &'static str| vec![Seg::Field("sensors"), Seg::Index(index), Seg::Field(field)];
        let (name, upper_field, upper, at) = match raw {
            SensorFile::Point { name, body, at } => (name, "body", body, at),
            SensorFile::Relative { name, upper, at, .. } => (name, "upper", upper, at),
        };
        self.name(&here("name"), NameKind::Sensor, name, seen);
        let role = if upper_field == "body" {
            format!("body of sensor `{name}`")
        } else {
            format!("upper body of sensor `{name}`")
        };
        let body = self.body_ref(&here(upper_field), upper, role, bodies);
        let at = self.point2(&here("at"), at, &|axis| format!("position {axis} of sensor `{name}`"));
        let lower = match raw {
            SensorFile::Point { .. } => None,
            SensorFile::Relative { lower: LowerFile::Body(lower), .. } => {
                let mut path = here("lower");
                path.push(Seg::Index(0));
                let lower_body =
                    self.body_ref(&path, lower, format!("lower body of sensor `{name}`"), bodies);
                if lower_body.is_some() && lower_body == body {
                    self.error(
                        &here("lower"),
                        Problem::SelfSensor { sensor: name.clone(), body: lower.clone() },
                    );
                }
                lower_body.map(LinkEnd::Body)
            }
            SensorFile::Relative { lower: LowerFile::Rail(rail), .. } => {
                // The rail's height is known under each rail link: the
                // sensor stands at one's x (its y may differ).
                let x = at[0].value;
                let on_rail: Vec<f64> = links
                    .iter()
                    .filter(|link| link.rail() == Some(*rail))
                    .map(|link| link.at[0].value)
                    .collect();
                if x.is_finite()
                    && !on_rail.iter().any(|&link_x| (link_x - x).abs() <= 1e-9 * link_x.abs().max(1.0))
                {
                    self.error(
                        &here("at"),
                        Problem::SensorOffRailLinks {
                            sensor: name.clone(),
                            rail: *rail,
                            x,
                            link_xs: on_rail,
                        },
                    );
                }
                Some(LinkEnd::Rail(*rail))
            }
        };
        Sensor { name: name.clone(), body: body.unwrap_or(0), at, lower }
    }
}
