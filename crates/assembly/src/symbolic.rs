//! The model's quantities as formulas: the generic assembly run over
//! [`Expression`] gives every matrix entry in terms of the named
//! parameters and each body's derived quantities.
//!
//! Symbols are the model's parameters (as written) and, per body, its
//! combined mass properties as the source uses them: `m_<body>`,
//! `Jx_<body>`, `Jy_<body>`, `Dxy_<body>`, `X_<body>`, `Y_<body>`,
//! `Z_<body>` (each non-identifier character of the body name replaced by
//! `_`). Each derived symbol has a definition in parameters, numbers and
//! other derived symbols (the parallel-axis theorem, docs/format.md "Loads").
//! Numbers written in the file stay numbers.

use std::collections::{BTreeMap, BTreeSet};

use railmodal_model::{MassProperties, Model, Quantity};

use crate::assemble::{Assembled, assemble, link_deflection_row, sensor_row};
use crate::charpoly::{PENCIL_LIMIT, pencil_determinant};
use crate::error::AssemblyError;
use crate::expression::Expression;
use crate::normalise::{Normalised, normalise};
use crate::quantities::Quantities;

/// A derived quantity of a body: one of its combined mass properties (base
/// body and loads) as the source uses them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Derived {
    /// The mass m, kg.
    Mass,
    /// The centre of mass's x, m.
    X,
    /// The centre of mass's y, m.
    Y,
    /// The centre of mass's z, m.
    Z,
    /// The roll inertia Jx about the centre of mass, kg·m².
    Jx,
    /// The pitch inertia Jy about the centre of mass, kg·m².
    Jy,
    /// The product of inertia Dxy about the centre of mass, kg·m².
    Dxy,
}

impl Derived {
    /// Every derived quantity, in the order they are defined (each
    /// definition may use those before it).
    pub const ALL: [Derived; 7] =
        [Derived::Mass, Derived::X, Derived::Y, Derived::Z, Derived::Jx, Derived::Jy, Derived::Dxy];

    /// The name that begins its symbol: `m`, `X`, `Y`, `Z`, `Jx`, `Jy`, `Dxy`
    /// ([`railmodal_model::DERIVED_SYMBOL_PREFIXES`], in the order of
    /// [`Derived::ALL`]: the one list, which validation checks names
    /// against).
    pub fn as_str(self) -> &'static str {
        railmodal_model::DERIVED_SYMBOL_PREFIXES[self as usize]
    }

    /// The centre's coordinate along `axis` (0: x, 1: y, 2: z).
    ///
    /// # Panics
    /// If `axis` is not 0, 1 or 2.
    pub fn centre(axis: usize) -> Derived {
        [Derived::X, Derived::Y, Derived::Z][axis]
    }

    /// Its value in combined mass properties.
    pub fn value(self, properties: &MassProperties) -> f64 {
        match self {
            Derived::Mass => properties.mass,
            Derived::X => properties.centre_of_mass[0],
            Derived::Y => properties.centre_of_mass[1],
            Derived::Z => properties.centre_of_mass[2],
            Derived::Jx => properties.jx,
            Derived::Jy => properties.jy,
            Derived::Dxy => properties.dxy,
        }
    }

    /// LaTeX for the quantity of a body whose name is already LaTeX:
    /// `m_{body}`, `J_{x,body}`, `D_{xy,body}`, ….
    fn latex(self, body: &str) -> String {
        match self {
            Derived::Jx => format!("J_{{x,{body}}}"),
            Derived::Jy => format!("J_{{y,{body}}}"),
            Derived::Dxy => format!("D_{{xy,{body}}}"),
            Derived::Mass | Derived::X | Derived::Y | Derived::Z => format!("{}_{{{body}}}", self.as_str()),
        }
    }
}

impl std::fmt::Display for Derived {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The derived symbol of `quantity` for body `name`.
pub fn derived_symbol(quantity: Derived, body: &str) -> String {
    railmodal_model::derived_symbol(quantity.as_str(), body)
}

/// Which symbols stay symbols.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum Keep {
    /// Every parameter and every derived body quantity.
    #[default]
    All,
    /// Only these names (parameters or derived symbols), and each derived
    /// symbol whose definition uses one of them; everything else becomes its
    /// number.
    Only(BTreeSet<String>),
}

/// A symbol of a symbolic assembly.
#[derive(Clone, Debug, PartialEq)]
pub struct SymbolInfo {
    /// Its value in the model.
    pub value: f64,
    /// For a derived body quantity: its definition; None for a parameter.
    pub definition: Option<Expression>,
    /// The body a derived symbol belongs to and the quantity; None for a
    /// parameter.
    pub derived_from: Option<(usize, Derived)>,
}

/// The quantities of a model as formulas, and what each symbol is.
#[derive(Clone, Debug)]
pub struct Symbolic<'a> {
    model: &'a Model,
    /// Every symbol in use (kept or not).
    symbols: BTreeMap<String, SymbolInfo>,
    /// The kept derived symbols of each body, by quantity (None: a number).
    body_symbols: Vec<BTreeMap<Derived, Option<String>>>,
    kept_parameters: BTreeSet<String>,
}

impl<'a> Symbolic<'a> {
    /// The symbolic quantities of `model`, keeping `keep` symbolic.
    ///
    /// Fails if a derived symbol's name clashes with a parameter or with
    /// another body's (bodies `a-1` and `a_1`), or if `keep` names something
    /// that is neither a parameter nor a derived symbol.
    pub fn new(model: &'a Model, keep: &Keep) -> Result<Self, AssemblyError> {
        let mut owners: BTreeMap<String, String> =
            model.parameters.iter().map(|p| (p.name.clone(), format!("parameter `{}`", p.name))).collect();
        for body in &model.bodies {
            for quantity in Derived::ALL {
                let symbol = derived_symbol(quantity, &body.name);
                let owner = format!("{quantity} of body `{}`", body.name);
                if let Some(first) = owners.insert(symbol.clone(), owner.clone()) {
                    return Err(AssemblyError::SymbolClash { symbol, first, second: owner });
                }
            }
        }
        if let Keep::Only(names) = keep {
            for name in names {
                if !owners.contains_key(name) {
                    return Err(AssemblyError::UnknownSymbol {
                        name: name.clone(),
                        known: owners.keys().cloned().collect(),
                    });
                }
            }
        }
        let kept_parameters: BTreeSet<String> = model
            .parameters
            .iter()
            .map(|p| p.name.clone())
            .filter(|name| match keep {
                Keep::All => true,
                Keep::Only(names) => names.contains(name),
            })
            .collect();
        let mut symbolic =
            Symbolic { model, symbols: BTreeMap::new(), body_symbols: Vec::new(), kept_parameters };
        for parameter in &model.parameters {
            symbolic.symbols.insert(
                parameter.name.clone(),
                SymbolInfo { value: parameter.value, definition: None, derived_from: None },
            );
        }
        for (index, body) in model.bodies.iter().enumerate() {
            let mut kept: BTreeMap<Derived, Option<String>> = BTreeMap::new();
            for quantity in Derived::ALL {
                let definition = symbolic.definition(index, quantity, &kept);
                let symbol = derived_symbol(quantity, &body.name);
                let listed = match keep {
                    Keep::All => true,
                    Keep::Only(names) => names.contains(&symbol),
                };
                // Kept if asked for, or if it depends on something kept:
                // `--symbols m_bogie` keeps the bogies' masses symbolic.
                let depends = !definition.symbols().is_empty();
                let value = quantity.value(&body.mass_properties);
                kept.insert(quantity, (listed || depends).then(|| symbol.clone()));
                symbolic.symbols.insert(
                    symbol,
                    SymbolInfo { value, definition: Some(definition), derived_from: Some((index, quantity)) },
                );
            }
            symbolic.body_symbols.push(kept);
        }
        Ok(symbolic)
    }

    /// A quantity of the file: its parameter if that is kept, else its
    /// number.
    fn quantity(&self, quantity: &Quantity) -> Expression {
        match &quantity.parameter {
            Some(name) if self.kept_parameters.contains(name) => Expression::symbol(name),
            _ => Expression::decimal(quantity.value),
        }
    }

    /// A derived quantity of body `body` as it enters formulas.
    fn derived(&self, body: usize, quantity: Derived) -> Expression {
        match self.body_symbols[body].get(&quantity) {
            Some(Some(symbol)) => Expression::symbol(symbol),
            _ => Expression::decimal(quantity.value(&self.model.bodies[body].mass_properties)),
        }
    }

    /// The definition of a derived quantity from the body's parts, in terms
    /// of kept symbols (`earlier` holds the body's quantities defined so far).
    fn definition(
        &self,
        body: usize,
        quantity: Derived,
        earlier: &BTreeMap<Derived, Option<String>>,
    ) -> Expression {
        let spec = &self.model.bodies[body];
        let earlier_symbol = |quantity: Derived| match earlier.get(&quantity) {
            Some(Some(symbol)) => Expression::symbol(symbol),
            _ => Expression::decimal(quantity.value(&spec.mass_properties)),
        };
        let base = &spec.base;
        let single = spec.loads.is_empty();
        let twelfth = || Expression::integer(1) / Expression::integer(12);
        let mut parts = vec![Part {
            mass: self.quantity(&base.mass),
            centre: base.centre_of_mass.clone().map(|q| self.quantity(&q)),
            jx: self.quantity(&base.jx),
            jy: self.quantity(&base.jy),
            dxy: self.quantity(&base.dxy),
        }];
        for load in &spec.loads {
            let mass = self.quantity(&load.mass);
            let [a, b, h] = load.size.clone().map(|q| self.quantity(&q));
            parts.push(Part {
                jx: twelfth() * mass.clone() * (b.clone() * b + h.clone() * h.clone()),
                jy: twelfth() * mass.clone() * (a.clone() * a + h.clone() * h),
                dxy: Expression::integer(0),
                centre: load.position.clone().map(|q| self.quantity(&q)),
                mass,
            });
        }
        let sum =
            |f: &dyn Fn(&Part) -> Expression| parts.iter().map(f).fold(Expression::integer(0), |t, x| t + x);
        let centre = |axis: usize| {
            if single {
                parts[0].centre[axis].clone()
            } else {
                sum(&|part| part.mass.clone() * part.centre[axis].clone()) / earlier_symbol(Derived::Mass)
            }
        };
        let offset =
            |part: &Part, axis: usize| part.centre[axis].clone() - earlier_symbol(Derived::centre(axis));
        match quantity {
            Derived::Mass => sum(&|part| part.mass.clone()),
            Derived::X => centre(0),
            Derived::Y => centre(1),
            Derived::Z => centre(2),
            Derived::Jx if single => parts[0].jx.clone(),
            Derived::Jy if single => parts[0].jy.clone(),
            Derived::Dxy if single => parts[0].dxy.clone(),
            Derived::Jx => sum(&|part| {
                let (dy, dz) = (offset(part, 1), offset(part, 2));
                part.jx.clone() + part.mass.clone() * (dy.clone() * dy + dz.clone() * dz)
            }),
            Derived::Jy => sum(&|part| {
                let (dx, dz) = (offset(part, 0), offset(part, 2));
                part.jy.clone() + part.mass.clone() * (dx.clone() * dx + dz.clone() * dz)
            }),
            Derived::Dxy => {
                sum(&|part| part.dxy.clone() + part.mass.clone() * offset(part, 0) * offset(part, 1))
            }
        }
    }

    /// Every symbol of the model (kept or not), with its value and
    /// definition.
    pub fn symbols(&self) -> &BTreeMap<String, SymbolInfo> {
        &self.symbols
    }

    /// The value of a symbol, NaN for a name that is not one.
    pub fn value(&self, symbol: &str) -> f64 {
        self.symbols.get(symbol).map_or(f64::NAN, |info| info.value)
    }

    /// The definitions of the derived symbols that `expressions` use, and of
    /// those their definitions use in turn.
    pub fn definitions<'e>(
        &self,
        expressions: impl IntoIterator<Item = &'e Expression>,
    ) -> BTreeMap<String, Expression> {
        let mut pending: Vec<String> = expressions
            .into_iter()
            .flat_map(|e| e.symbols().into_iter().map(str::to_owned).collect::<Vec<_>>())
            .collect();
        let mut definitions = BTreeMap::new();
        while let Some(symbol) = pending.pop() {
            if definitions.contains_key(&symbol) {
                continue;
            }
            if let Some(SymbolInfo { definition: Some(definition), .. }) = self.symbols.get(&symbol) {
                pending.extend(definition.symbols().into_iter().map(str::to_owned));
                definitions.insert(symbol, definition.clone());
            }
        }
        definitions
    }

    /// LaTeX for a symbol: derived quantities as `J_{x,\mathrm{body}}`,
    /// parameters split at their first `_` into a base and a subscript.
    pub fn latex_name(&self, symbol: &str) -> String {
        let escape = |text: &str| text.replace('_', "\\_").replace('-', "\\text{-}");
        if let Some(SymbolInfo { derived_from: Some((body, quantity)), .. }) = self.symbols.get(symbol) {
            let body = format!("\\mathrm{{{}}}", escape(&self.model.bodies[*body].name));
            return quantity.latex(&body);
        }
        let base = |text: &str| {
            if text.chars().count() == 1 { text.to_owned() } else { format!("\\mathit{{{}}}", escape(text)) }
        };
        match symbol.split_once('_') {
            Some((head, tail)) if !head.is_empty() && !tail.is_empty() => {
                format!("{}_{{\\mathrm{{{}}}}}", base(head), escape(tail))
            }
            _ => base(symbol),
        }
    }
}

/// One rigid part of a body (the base or a load) as formulas: its mass,
/// centre and inertia about its own centre.
struct Part {
    mass: Expression,
    centre: [Expression; 3],
    jx: Expression,
    jy: Expression,
    dxy: Expression,
}

impl Quantities for Symbolic<'_> {
    type Scalar = Expression;

    fn body_mass(&self, body: usize) -> Expression {
        self.derived(body, Derived::Mass)
    }

    fn body_jx(&self, body: usize) -> Expression {
        self.derived(body, Derived::Jx)
    }

    fn body_jy(&self, body: usize) -> Expression {
        self.derived(body, Derived::Jy)
    }

    fn body_dxy(&self, body: usize) -> Expression {
        self.derived(body, Derived::Dxy)
    }

    fn body_centre(&self, body: usize, axis: usize) -> Expression {
        self.derived(body, Derived::centre(axis))
    }

    fn link_position(&self, link: usize, axis: usize) -> Expression {
        self.quantity(&self.model.links[link].at[axis])
    }

    fn link_stiffness(&self, link: usize) -> Expression {
        self.quantity(&self.model.links[link].stiffness)
    }

    fn link_damping(&self, link: usize) -> Expression {
        self.quantity(&self.model.links[link].damping)
    }

    fn sensor_position(&self, sensor: usize, axis: usize) -> Expression {
        self.quantity(&self.model.sensors[sensor].at[axis])
    }

    fn gravity(&self) -> Expression {
        Expression::decimal(self.model.gravity)
    }
}

/// The frequency polynomial in closed form, lowest power of λ = p² first.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosedFormPolynomial {
    /// Coefficients of `det(M λ + K)`.
    pub coefficients: Vec<Expression>,
    /// Coefficients of `det((E+S) λ + D K) = det(M λ + K) / Π M_ii`.
    pub normalised: Vec<Expression>,
}

/// The default term budget of [`SymbolicAssembly::frequency_polynomial`]:
/// large enough for the source's quarter, planar and spatial models with
/// every quantity symbolic, small enough to answer in about a second.
pub const TERM_BUDGET: usize = 200_000;

/// The largest term budget taken: each term held costs about 270 bytes
/// (a rational coefficient and its exponents), so 5·10⁶ terms are about
/// 1.4 GB; a larger budget is refused before expanding, instead of the
/// expansion aborting when memory runs out.
pub const MAX_TERM_BUDGET: usize = 5_000_000;

/// The symbolic equations of motion of a model.
#[derive(Clone, Debug)]
pub struct SymbolicAssembly<'a> {
    /// The symbols and their values and definitions.
    pub quantities: Symbolic<'a>,
    /// M, B, K, Ke, Be and gravity as formulas.
    pub assembled: Assembled<Expression>,
    /// The source's normalised form as formulas.
    pub normalised: Normalised<Expression>,
    /// Each sensor's displacement row, by sensor.
    pub sensor_rows: Vec<Vec<Expression>>,
    /// Each link's deflection row (DOF part), by link.
    pub link_rows: Vec<Vec<Expression>>,
}

impl<'a> SymbolicAssembly<'a> {
    /// Assembles `model` with `keep` symbolic, by the same generic
    /// [`assemble`] that gives the numbers.
    pub fn new(model: &'a Model, keep: &Keep) -> Result<Self, AssemblyError> {
        let quantities = Symbolic::new(model, keep)?;
        let assembled = assemble(model, &quantities);
        let normalised = normalise(&assembled);
        let sensor_rows = (0..model.sensors.len()).map(|s| sensor_row(model, &quantities, s)).collect();
        let link_rows =
            (0..model.links.len()).map(|l| link_deflection_row(model, &quantities, l).dofs).collect();
        Ok(SymbolicAssembly { quantities, assembled, normalised, sensor_rows, link_rows })
    }

    /// The closed-form frequency polynomial: the coefficients of
    /// `det(M λ + K)` and of the normalised `det((E+S) λ + D K)` (which is
    /// the first divided by `Π M_ii`), lowest power first, within `budget`
    /// terms (see [`pencil_determinant`]).
    pub fn frequency_polynomial(&self, budget: usize) -> Result<ClosedFormPolynomial, AssemblyError> {
        let n = self.assembled.mass.rows();
        let over =
            |terms: usize, rows_done: usize| AssemblyError::OverBudget { budget, terms, rows_done, rows: n };
        if n > PENCIL_LIMIT {
            return Err(AssemblyError::TooManyDofs { dofs: n, limit: PENCIL_LIMIT });
        }
        if budget > MAX_TERM_BUDGET {
            return Err(AssemblyError::BudgetTooLarge { budget, limit: MAX_TERM_BUDGET });
        }
        let coefficients = pencil_determinant(&self.assembled.mass, &self.assembled.stiffness, budget)
            .map_err(|stopped| over(stopped.terms, stopped.rows_done))?;
        let diagonal =
            (0..n).fold(Expression::integer(1), |product, i| product * self.assembled.mass[(i, i)].clone());
        let normalised = coefficients.iter().map(|c| c.clone() / diagonal.clone()).collect();
        Ok(ClosedFormPolynomial { coefficients, normalised })
    }

    /// The value of `expression` at the model's values.
    pub fn evaluate(&self, expression: &Expression) -> f64 {
        expression.evaluate(&|symbol| self.quantities.value(symbol))
    }
}
