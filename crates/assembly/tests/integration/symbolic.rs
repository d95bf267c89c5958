//! The symbolic assembly against the numeric one: the same generic code over
//! formulas must give, evaluated at the model's values, the same numbers.

use proptest::prelude::*;
use railmodal_assembly::{
    Assembled, Derived, Expression, Keep, Matrix, Numeric, SymbolicAssembly, assemble, derived_symbol,
    link_deflection_row, normalise, sensor_row,
};
use railmodal_catalogue as catalogue;
use railmodal_catalogue::random::{self, Damping};
use railmodal_model::Model;

/// Evaluating a formula sums its terms in floating point: the result is
/// exact to a few ε of the sum of the terms' magnitudes. The numeric
/// assembly sums the contributions of the links in floating point too, and
/// where they cancel exactly (a coupling of a centred body) it leaves a
/// rounding residue of ε times the contributions, which are of the size of
/// the largest entries in the entry's row and column. 10⁻¹² of the larger
/// scale leaves three orders of margin for tens of terms.
const RELATIVE: f64 = 1e-12;

fn agrees_within(symbolic: &SymbolicAssembly, expression: &Expression, number: f64, scale: f64) -> bool {
    let value = symbolic.evaluate(expression);
    let scale = expression.magnitude(&|s| symbolic.quantities.value(s)).max(number.abs()).max(scale);
    (value - number).abs() <= RELATIVE * scale
}

fn agrees(symbolic: &SymbolicAssembly, expression: &Expression, number: f64) -> bool {
    agrees_within(symbolic, expression, number, 0.0)
}

fn check_matrix(
    symbolic: &SymbolicAssembly,
    name: &str,
    formulas: &Matrix<Expression>,
    numbers: &Matrix<f64>,
) {
    for i in 0..numbers.rows() {
        for j in 0..numbers.cols() {
            let (formula, number) = (&formulas[(i, j)], numbers[(i, j)]);
            let row = (0..numbers.cols()).map(|c| numbers[(i, c)].abs()).fold(0.0, f64::max);
            let column = (0..numbers.rows()).map(|r| numbers[(r, j)].abs()).fold(0.0, f64::max);
            assert!(
                agrees_within(symbolic, formula, number, row.max(column)),
                "{name}[{i},{j}] = {formula} evaluates to {}, the number is {number}",
                symbolic.evaluate(formula)
            );
        }
    }
}

fn check_model(label: &str, model: &Model) {
    let symbolic = SymbolicAssembly::new(model, &Keep::All).expect("symbolic assembly");
    let numeric: Assembled<f64> = assemble(model, &Numeric::new(model));
    let formulas = &symbolic.assembled;
    check_matrix(&symbolic, &format!("{label} M"), &formulas.mass, &numeric.mass);
    check_matrix(&symbolic, &format!("{label} B"), &formulas.damping, &numeric.damping);
    check_matrix(&symbolic, &format!("{label} K"), &formulas.stiffness, &numeric.stiffness);
    check_matrix(&symbolic, &format!("{label} Ke"), &formulas.input_stiffness, &numeric.input_stiffness);
    check_matrix(&symbolic, &format!("{label} Be"), &formulas.input_damping, &numeric.input_damping);
    for (formula, number) in formulas.gravity.iter().zip(&numeric.gravity) {
        assert!(agrees(&symbolic, formula, *number), "{label} gravity {formula} against {number}");
    }
    let normal = normalise(&numeric);
    let symbolic_normal = &symbolic.normalised;
    check_matrix(&symbolic, &format!("{label} E+S"), &symbolic_normal.mass, &normal.mass);
    check_matrix(&symbolic, &format!("{label} D·B"), &symbolic_normal.damping, &normal.damping);
    check_matrix(&symbolic, &format!("{label} D·K"), &symbolic_normal.stiffness, &normal.stiffness);
    check_matrix(
        &symbolic,
        &format!("{label} D·Ke"),
        &symbolic_normal.input_stiffness,
        &normal.input_stiffness,
    );
    let quantities = Numeric::new(model);
    for (link, row) in symbolic.link_rows.iter().enumerate() {
        let numbers = link_deflection_row(model, &quantities, link).dofs;
        for (formula, number) in row.iter().zip(numbers) {
            assert!(agrees(&symbolic, formula, number), "{label} link {link}: {formula} against {number}");
        }
    }
    for (sensor, row) in symbolic.sensor_rows.iter().enumerate() {
        for (formula, number) in row.iter().zip(sensor_row(model, &quantities, sensor)) {
            assert!(
                agrees(&symbolic, formula, number),
                "{label} sensor {sensor}: {formula} against {number}"
            );
        }
    }
    // Each derived symbol's definition gives its value, to the rounding of
    // the numeric combination of the body's parts.
    for (symbol, info) in symbolic.quantities.symbols() {
        if let Some(definition) = &info.definition {
            let value = symbolic.evaluate(definition);
            let parts = info.derived_from.map_or(0.0, |(body, quantity)| parts_scale(model, body, quantity));
            let scale =
                definition.magnitude(&|s| symbolic.quantities.value(s)).max(info.value.abs()).max(parts);
            assert!(
                (value - info.value).abs() <= RELATIVE * scale,
                "{label}: {symbol} = {definition} is {value}, not {}",
                info.value
            );
        }
    }
}

/// The size of the terms the numeric combination of body `body`'s parts
/// (its base and loads) sums for `quantity`: its rounding is ε times this,
/// not times the result, where the parts cancel. The exact formula keeps no
/// such terms (regression: a random model's Y of 1.3·10⁻⁷ m, the loads' y
/// of order 10⁻² cancelling, differed from the exact one by 1.8·10⁻¹² of
/// itself).
fn parts_scale(model: &Model, body: usize, quantity: Derived) -> f64 {
    let body = &model.bodies[body];
    let base = &body.base;
    let parts: Vec<railmodal_model::MassProperties> = std::iter::once(railmodal_model::MassProperties {
        mass: base.mass.value,
        centre_of_mass: base.centre_of_mass.clone().map(|q| q.value),
        jx: base.jx.value,
        jy: base.jy.value,
        dxy: base.dxy.value,
    })
    .chain(body.loads.iter().map(|load| load.mass_properties()))
    .collect();
    let total: f64 = parts.iter().map(|p| p.mass).sum();
    let sum = |term: &dyn Fn(&railmodal_model::MassProperties, [f64; 3]) -> f64| {
        parts.iter().map(|p| term(p, p.centre_of_mass)).sum::<f64>()
    };
    match quantity {
        Derived::Mass => total,
        Derived::X => sum(&|p, c| p.mass * c[0].abs()) / total,
        Derived::Y => sum(&|p, c| p.mass * c[1].abs()) / total,
        Derived::Z => sum(&|p, c| p.mass * c[2].abs()) / total,
        Derived::Jx => sum(&|p, c| p.jx.abs() + p.mass * (c[1] * c[1] + c[2] * c[2])),
        Derived::Jy => sum(&|p, c| p.jy.abs() + p.mass * (c[0] * c[0] + c[2] * c[2])),
        Derived::Dxy => sum(&|p, c| p.dxy.abs() + p.mass * (c[0] * c[1]).abs()),
    }
}

#[test]
fn every_fixture_evaluates_to_its_numeric_matrices() {
    for &stem in catalogue::MODELS {
        check_model(stem, &catalogue::model(stem));
    }
}

/// Every symbol says what it is: a parameter (no definition), or one
/// derived quantity of one body, named after both and worth that quantity
/// of the body's combined mass properties; each body has all seven.
#[test]
fn each_symbol_names_its_body_and_quantity() {
    for &stem in catalogue::MODELS {
        let model = catalogue::model(stem);
        let symbolic = SymbolicAssembly::new(&model, &Keep::All).expect("assembles");
        let symbols = symbolic.quantities.symbols();
        let mut derived = vec![Vec::new(); model.bodies.len()];
        for (symbol, info) in symbols {
            match info.derived_from {
                None => {
                    assert!(info.definition.is_none(), "{stem}: {symbol}");
                    let parameter = model.parameters.iter().find(|p| &p.name == symbol);
                    assert_eq!(parameter.map(|p| p.value), Some(info.value), "{stem}: {symbol}");
                }
                Some((body, quantity)) => {
                    assert!(info.definition.is_some(), "{stem}: {symbol}");
                    assert_eq!(*symbol, derived_symbol(quantity, &model.bodies[body].name), "{stem}");
                    assert_eq!(
                        info.value,
                        quantity.value(&model.bodies[body].mass_properties),
                        "{stem}: {symbol}"
                    );
                    derived[body].push(quantity);
                }
            }
        }
        for (body, mut quantities) in derived.into_iter().enumerate() {
            quantities.sort();
            assert_eq!(quantities, Derived::ALL, "{stem}: body {body}");
        }
        let body = &model.bodies[0];
        let latex = |quantity| symbolic.quantities.latex_name(&derived_symbol(quantity, &body.name));
        let name = format!("\\mathrm{{{}}}", body.name.replace('_', "\\_").replace('-', "\\text{-}"));
        assert_eq!(latex(Derived::Mass), format!("m_{{{name}}}"), "{stem}");
        assert_eq!(latex(Derived::Jx), format!("J_{{x,{name}}}"), "{stem}");
        assert_eq!(latex(Derived::Dxy), format!("D_{{xy,{name}}}"), "{stem}");
        assert_eq!(latex(Derived::Z), format!("Z_{{{name}}}"), "{stem}");
    }
    assert_eq!(Derived::ALL.map(Derived::as_str), ["m", "X", "Y", "Z", "Jx", "Jy", "Dxy"]);
    assert_eq!([0, 1, 2].map(Derived::centre), [Derived::X, Derived::Y, Derived::Z]);
}

#[test]
fn keeping_only_some_symbols_gives_the_same_numbers() {
    let model = catalogue::model("wagon-D");
    let keep = Keep::Only(["k_p".to_owned(), "k_s".to_owned()].into_iter().collect());
    let symbolic = SymbolicAssembly::new(&model, &keep).expect("symbolic assembly");
    let numeric = assemble(&model, &Numeric::new(&model));
    check_matrix(&symbolic, "K", &symbolic.assembled.stiffness, &numeric.stiffness);
    let used: std::collections::BTreeSet<String> = (0..9)
        .flat_map(|i| (0..9).map(move |j| (i, j)))
        .flat_map(|(i, j)| {
            symbolic.assembled.stiffness[(i, j)].symbols().into_iter().map(str::to_owned).collect::<Vec<_>>()
        })
        .collect();
    assert_eq!(used, ["k_p", "k_s"].map(str::to_owned).into_iter().collect());
    // Masses are numbers now.
    assert!(symbolic.assembled.mass[(0, 0)].as_constant().is_some());
}

#[test]
fn a_kept_parameter_keeps_the_derived_quantities_that_use_it() {
    let model = catalogue::model("wagon");
    let keep = Keep::Only(["m_bogie".to_owned()].into_iter().collect());
    let symbolic = SymbolicAssembly::new(&model, &keep).expect("symbolic assembly");
    let bogie = model.body_index("bogie-1").expect("bogie");
    let bounce = model.dofs.iter().position(|dof| dof.body == bogie).expect("a bogie DOF");
    assert_eq!(symbolic.assembled.mass[(bounce, bounce)], Expression::symbol("m_bogie_1"));
    let definitions = symbolic.quantities.definitions([&symbolic.assembled.mass[(bounce, bounce)]]);
    assert_eq!(definitions.get("m_bogie_1"), Some(&Expression::symbol("m_bogie")));
}

#[test]
fn unknown_and_clashing_symbols_are_refused() {
    let model = catalogue::model("wagon");
    let unknown = SymbolicAssembly::new(&model, &Keep::Only(["k_q".to_owned()].into_iter().collect()));
    let Err(railmodal_assembly::AssemblyError::UnknownSymbol { name, known }) = unknown else {
        panic!("accepted")
    };
    assert_eq!(name, "k_q");
    assert!(known.contains(&"k_p".to_owned()) && known.contains(&"Jy_bogie_2".to_owned()));
    // A parameter named like the derived mass of the body `plate` is
    // refused by validation, so no command meets it (the assembly's own
    // check stays for models built in code).
    let text = catalogue::model_text("quarter").replace("parameters: {", "parameters: { \"m_plate\": 1.0,");
    let errors = Model::from_ron("clash", &text).expect_err("a clash");
    assert!(
        errors.0.iter().any(|error| matches!(
            &error.problem,
            railmodal_model::Problem::DerivedSymbolClash { symbol, body, other: None }
                if symbol == "m_plate" && body == "plate"
        )),
        "{errors}"
    );
}

#[test]
fn a_model_beyond_the_expansion_limit_is_refused_by_name() {
    // A chain of 17 point masses, each on a spring to the one below.
    let dofs = railmodal_assembly::PENCIL_LIMIT + 1;
    let bodies: Vec<String> = (0..dofs)
        .map(|i| {
            format!("Body(name: \"b{i}\", dofs: [Bounce], mass: 1.0, centre_of_mass: (0.0, 0.0, {i}.0))")
        })
        .collect();
    let links: Vec<String> = (0..dofs)
        .map(|i| {
            let lower = if i == 0 { "Rail(Left)".to_owned() } else { format!("Body(\"b{}\")", i - 1) };
            format!(
                "Link(name: \"s{i}\", at: (0.0, 0.0), upper: \"b{i}\", lower: {lower}, stiffness: 1000.0)"
            )
        })
        .collect();
    let text =
        format!("Model(name: \"chain\", bodies: [{}], links: [{}])", bodies.join(", "), links.join(", "));
    let (model, _) = Model::from_ron("chain", &text).expect("valid");
    let assembly = SymbolicAssembly::new(&model, &Keep::All).expect("symbolic matrices of any size");
    let error = assembly.frequency_polynomial(railmodal_assembly::TERM_BUDGET).expect_err("too many DOFs");
    assert_eq!(error, railmodal_assembly::AssemblyError::TooManyDofs { dofs, limit: dofs - 1 });
}

fn config() -> ProptestConfig {
    let mut config = ProptestConfig::default();
    if std::env::var_os("PROPTEST_CASES").is_none() {
        config.cases = 64;
    }
    config
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_models_evaluate_to_their_numeric_matrices(model in random::model(Damping::Either)) {
        check_model("random", &model);
    }
}

/// Replaces every derived body quantity by its definition and each signed
/// coordinate parameter by the source's distance with its sign, so that
/// entries can be compared with the source's formulas as written.
fn in_source_terms(assembly: &SymbolicAssembly, entry: &Expression, signed: &[(&str, &str)]) -> Expression {
    let definitions = assembly.quantities.definitions([entry]);
    entry
        .substitute(&|symbol| {
            if let Some((_, replacement)) = signed.iter().find(|(name, _)| *name == symbol) {
                return Some(parse(replacement));
            }
            definitions.get(symbol).cloned()
        })
        .expect("substitutable")
}

fn parse(text: &str) -> Expression {
    Expression::parse(text).unwrap_or_else(|error| panic!("{error}"))
}

/// The source's planar model (Klimenda et al. 2022, §2.1.2) with every
/// quantity named as the source names it. Springs 1 (+lx1, +ly1),
/// 2 (−lx2, +ly2), 3 (−lx2, −ly2), 4 (+lx1, −ly1) from the geometric centre
/// C, k1 = k4, k2 = k3, the centre of gravity ex ahead of C. A model file
/// cannot write `−lx2`, so the rear and right coordinates are parameters
/// `x_rear`, `y_3`, `y_4` holding the negative values, replaced by −lx2,
/// −ly2, −ly1 before the comparison.
const SOURCE_PLANAR: &str = r#"Model(
    name: "source planar",
    parameters: { "m": 20.0, "Jx": 0.4, "Jy": 1.1, "ex": 0.04, "k1": 2200.0, "k2": 1800.0, "b1": 15.0, "b2": 12.0,
                  "lx1": 0.35, "x_rear": -0.33, "ly1": 0.2, "ly2": 0.21, "y_3": -0.21, "y_4": -0.2 },
    bodies: [Body(name: "plate", dofs: [Bounce, Roll, Pitch], mass: "m", centre_of_mass: ("ex", 0.0, 0.0),
                  inertia: (jx: "Jx", jy: "Jy"))],
    links: [
        Link(name: "s1", at: ("lx1", "ly1"), upper: "plate", lower: Rail(Left), stiffness: "k1", damping: "b1"),
        Link(name: "s2", at: ("x_rear", "ly2"), upper: "plate", lower: Rail(Left), stiffness: "k2", damping: "b2"),
        Link(name: "s3", at: ("x_rear", "y_3"), upper: "plate", lower: Rail(Right), stiffness: "k2", damping: "b2"),
        Link(name: "s4", at: ("lx1", "y_4"), upper: "plate", lower: Rail(Right), stiffness: "k1", damping: "b1"),
    ],
)"#;

#[test]
fn the_source_planar_entries_are_reproduced_with_its_misprints_corrected() {
    let (model, _) = Model::from_ron("source planar", SOURCE_PLANAR).expect("valid");
    let assembly = SymbolicAssembly::new(&model, &Keep::All).expect("symbolic");
    let signed = [("x_rear", "-lx2"), ("y_3", "-ly2"), ("y_4", "-ly1")];
    let (w, roll, pitch) = (0, 1, 2);
    let dk = |i: usize, j: usize| in_source_terms(&assembly, &assembly.normalised.stiffness[(i, j)], &signed);
    let db = |i: usize, j: usize| in_source_terms(&assembly, &assembly.normalised.damping[(i, j)], &signed);

    // As printed (§2.1.2, eqs. 12–13), signs restored from the text.
    let a11 = parse("2/m*(k1 + k2)");
    let a13 = parse("2/m*(k1*lx1 - k2*lx2)") - parse("ex") * a11.clone();
    let a22 = parse("2/Jx*(k1*ly1^2 + k2*ly2^2)");
    let a33_printed = parse("1/Jy*(2*(k1*lx1^2 + k2*lx2^2))") + parse("ex^2*m/Jy") * a11.clone();
    let b11 = parse("2/m*(b1 + b2)");
    let b13 = parse("2/m*(b1*lx1 - b2*lx2)") - parse("ex") * b11.clone();
    assert_eq!(dk(w, w), a11);
    assert_eq!(db(w, w), b11);
    assert_eq!(dk(roll, roll), a22);
    assert_eq!(db(roll, roll), parse("2/Jx*(b1*ly1^2 + b2*ly2^2)"), "b22 sums to 2, not to 3 as printed");
    // railmodal's angles are right-handed about +x and +y; the source's point
    // displacement w + x φy − y φx flips both, so bounce–pitch entries
    // change sign.
    assert_eq!(dk(w, pitch), -a13.clone());
    assert_eq!(db(w, pitch), -b13.clone());
    // a31 = (m/Jy) a13: the source prints m Jx⁻¹ a13, dividing the pitch row
    // by the roll inertia.
    assert_eq!(dk(pitch, w), -(parse("m/Jy") * a13.clone()));
    assert_ne!(dk(pitch, w), -(parse("m/Jx") * a13.clone()));
    // a33 lacks the cross term −4 ex (k1 lx1 − k2 lx2)/Jy in the source.
    let cross = parse("-4*ex/Jy*(k1*lx1 - k2*lx2)");
    assert_eq!(dk(pitch, pitch), a33_printed.clone() + cross);
    assert_ne!(dk(pitch, pitch), a33_printed);
    // F3 = Jy⁻¹ [Σ₁,₄ Φ lx − Σ₂,₃ Φ lx − ex ΣΦ] with Φ = k h + b h′: the
    // source prints + ex ΣΦ, against its own a13. Front heights h1 = h4,
    // rear h2 = h3; railmodal's sign is again the opposite.
    let dke = |i: usize, c: usize| {
        in_source_terms(&assembly, &assembly.normalised.input_stiffness[(i, c)], &signed)
    };
    let front = dke(pitch, 0) + dke(pitch, 3);
    let rear = dke(pitch, 1) + dke(pitch, 2);
    assert_eq!(front, -parse("1/Jy*(2*k1*lx1 - 2*ex*k1)"));
    assert_eq!(rear, -parse("1/Jy*(-2*k2*lx2 - 2*ex*k2)"));
    // The bounce–pitch factor's constant term a11 a33 − a13 a31 does not
    // depend on ex once a31 and a33 are right.
    let constant = dk(w, w) * dk(pitch, pitch) - dk(w, pitch) * dk(pitch, w);
    assert_eq!(constant, parse("4*k1*k2*(lx1 + lx2)^2/(m*Jy)"));
    // Roll decouples (ey = 0, symmetric springs).
    for (i, j) in [(w, roll), (roll, w), (roll, pitch), (pitch, roll)] {
        assert!(dk(i, j).is_empty() && db(i, j).is_empty(), "({i}, {j}) = {}", dk(i, j));
    }
}

/// The source's quarter model (§2.1.3): four equal springs k and dampers b
/// at (±lx, ±ly), the centre of gravity at the geometric centre.
const SOURCE_QUARTER: &str = r#"Model(
    name: "source quarter",
    parameters: { "m": 20.0, "Jx": 0.4, "Jy": 1.1, "k": 2000.0, "b": 15.0, "lx": 0.35, "ly": 0.2,
                  "x_neg": -0.35, "y_neg": -0.2 },
    bodies: [Body(name: "plate", dofs: [Bounce, Roll, Pitch], mass: "m", centre_of_mass: (0.0, 0.0, 0.0),
                  inertia: (jx: "Jx", jy: "Jy"))],
    links: [
        Link(name: "s1", at: ("lx", "ly"), upper: "plate", lower: Rail(Left), stiffness: "k", damping: "b"),
        Link(name: "s2", at: ("x_neg", "ly"), upper: "plate", lower: Rail(Left), stiffness: "k", damping: "b"),
        Link(name: "s3", at: ("x_neg", "y_neg"), upper: "plate", lower: Rail(Right), stiffness: "k", damping: "b"),
        Link(name: "s4", at: ("lx", "y_neg"), upper: "plate", lower: Rail(Right), stiffness: "k", damping: "b"),
    ],
)"#;

#[test]
fn the_source_quarter_entries_are_reproduced_with_b_where_it_prints_k() {
    let (model, _) = Model::from_ron("source quarter", SOURCE_QUARTER).expect("valid");
    let assembly = SymbolicAssembly::new(&model, &Keep::All).expect("symbolic");
    let signed = [("x_neg", "-lx"), ("y_neg", "-ly"), ("X_plate", "0"), ("Y_plate", "0")];
    let dk = |i: usize, j: usize| in_source_terms(&assembly, &assembly.normalised.stiffness[(i, j)], &signed);
    let db = |i: usize, j: usize| in_source_terms(&assembly, &assembly.normalised.damping[(i, j)], &signed);
    assert_eq!(dk(0, 0), parse("4/m*k"));
    assert_eq!(dk(1, 1), parse("4/Jx*k*ly^2"));
    assert_eq!(dk(2, 2), parse("4/Jy*k*lx^2"));
    assert_eq!(db(0, 0), parse("4/m*b"));
    // Printed as 4 Jx⁻¹ k ly² and 4 Jy⁻¹ k lx²: the damping entries carry b.
    assert_eq!(db(1, 1), parse("4/Jx*b*ly^2"));
    assert_eq!(db(2, 2), parse("4/Jy*b*lx^2"));
    for i in 0..3 {
        for j in 0..3 {
            if i != j {
                assert!(dk(i, j).is_empty() && db(i, j).is_empty(), "({i}, {j})");
            }
        }
    }
    // The input columns: F1 = 4 m⁻¹ (k h + b h') for equal heights.
    let column_sum = |matrix: &Matrix<Expression>| {
        (0..4)
            .fold(Expression::integer(0), |sum, c| sum + in_source_terms(&assembly, &matrix[(0, c)], &signed))
    };
    assert_eq!(column_sum(&assembly.normalised.input_stiffness), parse("4*k/m"));
    assert_eq!(column_sum(&assembly.normalised.input_damping), parse("4*b/m"));
}

#[test]
fn the_closed_form_polynomial_of_the_quarter_car_is_written_out() {
    // Two masses: sprung m1 on k1 over unsprung m2 on the tyre k2:
    // det(Mλ + K) = m1 m2 λ² + (m1 (k1 + k2) + m2 k1) λ + k1 k2, so the
    // monic form λ² + 4783 λ + 2.93·10⁵ of Barton & Fieldhouse.
    let model = catalogue::model("published/barton-fieldhouse-quarter-car");
    let assembly = SymbolicAssembly::new(&model, &Keep::All).expect("symbolic");
    let polynomial = assembly.frequency_polynomial(railmodal_assembly::TERM_BUDGET).expect("within budget");
    let numeric = assemble(&model, &Numeric::new(&model));
    let numbers = railmodal_assembly::pencil_determinant(&numeric.mass, &numeric.stiffness, usize::MAX)
        .expect("numbers");
    for (formula, number) in polynomial.coefficients.iter().zip(&numbers) {
        assert!(agrees(&assembly, formula, *number), "{formula} against {number}");
    }
    // Sprung m_sprung on the suspension k_s over unsprung m_unsprung on the tyre k_t.
    let written_out =
        [parse("k_s*k_t"), parse("m_sprung*(k_s + k_t) + m_unsprung*k_s"), parse("m_sprung*m_unsprung")];
    assert_eq!(polynomial.coefficients, written_out);
    // Normalised: divided by the product of the diagonal masses.
    let diagonal = assembly.assembled.mass[(0, 0)].clone() * assembly.assembled.mass[(1, 1)].clone();
    assert_eq!(polynomial.normalised[2], Expression::integer(1));
    assert_eq!(polynomial.normalised[0].clone() * diagonal, polynomial.coefficients[0]);
}

#[test]
fn the_term_budget_is_enforced_and_reported() {
    let model = catalogue::model("wagon-D");
    let assembly = SymbolicAssembly::new(&model, &Keep::All).expect("symbolic");
    let error = assembly.frequency_polynomial(1000).expect_err("over a budget of 1000 terms");
    let railmodal_assembly::AssemblyError::OverBudget { budget, terms, rows_done, rows } = error else {
        panic!("{error:?}")
    };
    assert_eq!((budget, rows), (1000, 9));
    assert!(terms > 1000 && rows_done < 9);
}

/// Regression (a random model CI drew): loads whose y nearly cancel leave
/// a centre of mass of about 10⁻⁷ m whose numeric value carries the
/// rounding of the 10⁻² m terms; the exact formula agrees to that
/// rounding, not to 10⁻¹² of the tiny result.
#[test]
fn a_centre_of_mass_where_the_parts_cancel_agrees_to_their_rounding() {
    let mut found_cancellation = false;
    for k in 1..200 {
        let y = 0.0137 + k as f64 * 1.1e-5;
        let text = format!(
            "Model(name: \"cancel\", bodies: [Body(name: \"deck\", dofs: [Bounce, Roll, Pitch], mass: 3.1, \
             centre_of_mass: (0.1, {y:?}, 0.2), inertia: (jx: 1.0, jy: 2.0), \
             loads: [Load(name: \"a\", mass: 7.3, position: (-0.3, {:?}, 0.4), size: (0.1, 0.1, 0.1))])], \
             links: [Link(name: \"k1\", at: (0.5, 0.5), upper: \"deck\", lower: Rail(Left), stiffness: 1000.0), \
             Link(name: \"k2\", at: (-0.5, 0.5), upper: \"deck\", lower: Rail(Left), stiffness: 1000.0), \
             Link(name: \"k3\", at: (0.0, -0.5), upper: \"deck\", lower: Rail(Right), stiffness: 1000.0)])",
            -(3.1 * y - 1.3e-9) / 7.3
        );
        let (model, _) = Model::from_ron("cancel", &text).expect("valid");
        let centre = model.bodies[0].mass_properties.centre_of_mass[1];
        found_cancellation |= centre.abs() < 1e-6;
        check_model("cancel", &model);
    }
    assert!(found_cancellation, "the parts did not cancel: the test proves nothing");
}
