//! Changing a named parameter of a validated model in place, for sweeps.

use crate::error::Problem;
use crate::mass::MassProperties;
use crate::model::{Body, Load, Model, Quantity};

impl Model {
    /// The value of parameter `name`, if the model defines it.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.parameters.iter().find(|p| p.name == name).map(|p| p.value)
    }

    /// The value of parameter `name`, or the one error for a name the
    /// model does not define ([`Problem::UnknownParameter`], whose help is
    /// the "did you mean" of every unknown name): the rule `sweep`, `fit`,
    /// [`Model::set_parameter`] and Python's `with_parameters` share.
    pub fn known_parameter(&self, name: &str) -> Result<f64, Problem> {
        self.parameter(name).ok_or_else(|| Problem::UnknownParameter {
            name: name.to_owned(),
            known: self.parameters.iter().map(|p| p.name.clone()).collect(),
        })
    }

    /// Sets parameter `name` to `value` everywhere it is used, recomputes the
    /// bodies' combined mass properties, and checks again what validation
    /// checks of numbers (positive masses and needed inertias, positive
    /// definite roll–pitch inertia, non-negative stiffness and damping, at
    /// least one of them per link). Without locations: the value comes from
    /// the caller, not from the file.
    ///
    /// On an error the model is left with the new value and must not be
    /// used; callers sweep a copy. A name the model does not define is
    /// [`Problem::UnknownParameter`] ([`Model::known_parameter`]), and the
    /// model is then unchanged.
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), Problem> {
        self.known_parameter(name)?;
        let parameter = self.parameters.iter_mut().find(|p| p.name == name);
        let parameter = parameter.unwrap_or_else(|| unreachable!("`{name}` is known"));
        if let Some(problem) = crate::rules::magnitude(value, || format!("parameter `{name}`")) {
            return Err(problem);
        }
        parameter.value = value;
        let set = |q: &mut Quantity| {
            if q.parameter.as_deref() == Some(name) {
                q.value = value;
            }
        };
        // A body the parameter does not enter is as valid as it was: only
        // those it enters are judged again (a stiffness sweep re-checks no
        // body at all).
        let entered: Vec<usize> = self
            .parameter_uses(name)
            .iter()
            .filter_map(|used| match used.owner {
                crate::Owner::Body(index) => Some(index),
                _ => None,
            })
            .collect();
        for (index, body) in self.bodies.iter_mut().enumerate() {
            if !entered.contains(&index) {
                continue;
            }
            let base = &mut body.base;
            [&mut base.mass, &mut base.jx, &mut base.jy, &mut base.dxy].into_iter().for_each(set);
            base.centre_of_mass.iter_mut().for_each(set);
            for load in &mut body.loads {
                set(&mut load.mass);
                load.position.iter_mut().chain(load.size.iter_mut()).for_each(set);
            }
            check_body(body)?;
        }
        for link in &mut self.links {
            link.at.iter_mut().for_each(set);
            set(&mut link.stiffness);
            set(&mut link.damping);
            if let Some((_, problem)) =
                crate::rules::link_problems(&link.name, link.stiffness.value, link.damping.value)
                    .into_iter()
                    .next()
            {
                return Err(problem);
            }
        }
        for sensor in &mut self.sensors {
            sensor.at.iter_mut().for_each(set);
        }
        Ok(())
    }
}

fn check_body(body: &mut Body) -> Result<(), Problem> {
    let name = &body.name;
    let base = &body.base;
    let own = crate::rules::body_problems(
        name,
        crate::model::body_values(base),
        &crate::model::load_values(&body.loads),
    );
    if let Some((_, problem)) = own.into_iter().next() {
        return Err(problem);
    }
    let mut parts = vec![MassProperties {
        mass: base.mass.value,
        centre_of_mass: base.centre_of_mass.clone().map(|q| q.value),
        jx: base.jx.value,
        jy: base.jy.value,
        dxy: base.dxy.value,
    }];
    let base_problems = if body.loads.is_empty() {
        Vec::new()
    } else {
        crate::model::inertia_problems(name, body.dofs, &parts[0], "its own, without its loads")
    };
    parts.extend(body.loads.iter().map(Load::mass_properties));
    let combined = MassProperties::combine(&parts);
    let problems = crate::model::inertia_problems(name, body.dofs, &combined, "with its loads");
    if let Some(problem) = base_problems.into_iter().chain(problems).next() {
        return Err(problem);
    }
    body.mass_properties = combined;
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::{Model, Problem};

    const TEXT: &str = r#"Model(
        name: "t",
        parameters: { "m": 10.0, "x": 0.5, "k": 100.0 },
        bodies: [Body(name: "b", dofs: [Bounce, Roll, Pitch], mass: 5.0, centre_of_mass: (0.0, 0.0, 0.0),
            inertia: (jx: 1.0, jy: 1.0), loads: [Load(name: "l", mass: "m", position: ("x", 0.2, 0.0))])],
        links: [
            Link(name: "a", at: (1.0, 1.0), upper: "b", lower: Rail(Left), stiffness: "k"),
            Link(name: "c", at: (-1.0, 1.0), upper: "b", lower: Rail(Left), stiffness: 100.0),
            Link(name: "d", at: (0.0, -1.0), upper: "b", lower: Rail(Right), stiffness: 100.0),
        ],
    )"#;

    #[test]
    fn a_parameter_change_matches_a_model_written_with_the_new_value() {
        let (mut swept, _) = Model::from_ron("t", TEXT).expect("valid");
        swept.set_parameter("x", 1.5).expect("valid value");
        swept.set_parameter("m", 20.0).expect("valid value");
        let written = TEXT.replace(r#""m": 10.0, "x": 0.5"#, r#""m": 20.0, "x": 1.5"#);
        let (expected, _) = Model::from_ron("t", &written).expect("valid");
        assert_eq!(swept, expected);
    }

    /// Every quantity a sweep can reach through a parameter.
    const NAMED: &str = r#"Model(
        name: "named",
        parameters: { "m": 10.0, "jx": 1.0, "dxy": 0.2, "k": 100.0, "b": 5.0, "a": 0.4 },
        bodies: [Body(name: "plate", dofs: [Bounce, Roll, Pitch], mass: 5.0, centre_of_mass: (0.0, 0.0, 0.0),
            inertia: (jx: "jx", jy: 1.0, dxy: "dxy"), loads: [Load(name: "l", mass: "m", position: (0.5, 0.2, 0.0), size: ("a", 0.1, 0.1))])],
        links: [
            Link(name: "s1", at: (1.0, 1.0), upper: "plate", lower: Rail(Left), stiffness: "k", damping: "b"),
            Link(name: "s2", at: (-1.0, 1.0), upper: "plate", lower: Rail(Left), stiffness: 100.0),
            Link(name: "s3", at: (0.0, -1.0), upper: "plate", lower: Rail(Right), stiffness: 100.0),
        ],
    )"#;

    /// Regression (issue 28, item 3): `set_parameter` panicked on a name
    /// the model does not define, so every caller checked first, each with
    /// its own message. It is the one error now, with the one "did you
    /// mean", and the model is left as it was.
    #[test]
    fn an_unknown_parameter_is_an_error_that_leaves_the_model_unchanged() {
        let (model, _) = Model::from_ron("t", TEXT).expect("valid");
        let mut changed = model.clone();
        let problem = changed.set_parameter("kk", 1.0).expect_err("not a parameter");
        assert_eq!(
            problem,
            Problem::UnknownParameter { name: "kk".into(), known: vec!["m".into(), "x".into(), "k".into()] }
        );
        assert_eq!(problem.help().as_deref(), Some("did you mean `k`?"));
        assert_eq!(changed, model);
        assert_eq!(model.known_parameter("x"), Ok(0.5));
        let far = model.known_parameter("stiffness").expect_err("not a parameter");
        assert_eq!(far.help().as_deref(), Some("the parameters are: `m`, `x`, `k`"));
    }

    fn refused(text: &str, name: &str, value: f64) -> Problem {
        let (mut model, _) = Model::from_ron("t", text).expect("valid");
        model.set_parameter(name, value).expect_err("an invalid value")
    }

    #[test]
    fn an_invalid_value_is_refused_with_what_is_wrong() {
        assert_eq!(
            refused(TEXT, "m", -1.0),
            Problem::NotPositive {
                what: "mass of load `l` on body `b`".to_owned(),
                value: -1.0,
                unit: " kg"
            }
        );
        assert_eq!(
            refused(TEXT, "k", -1.0),
            Problem::Negative { what: "stiffness of link `a`".to_owned(), value: -1.0, unit: " N/m" }
        );
        assert_eq!(refused(TEXT, "k", 0.0), Problem::EmptyLink { link: "a".to_owned() });
        assert_eq!(
            refused(TEXT, "k", 3e20),
            Problem::OutOfRange { what: "parameter `k`".to_owned(), value: 3e20 }
        );
        assert_eq!(
            refused(TEXT, "x", 1e-300),
            Problem::OutOfRange { what: "parameter `x`".to_owned(), value: 1e-300 }
        );
        for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            match refused(TEXT, "k", value) {
                Problem::NonFinite { what, value: found } => {
                    assert_eq!(what, "parameter `k`");
                    assert!(found.is_nan() && value.is_nan() || found == value, "{found} for {value}");
                }
                other => panic!("{value}: {other:?}"),
            }
        }
    }

    #[test]
    fn every_rule_a_sweep_checks_names_its_quantity() {
        assert_eq!(
            refused(NAMED, "jx", -0.5),
            Problem::Negative { what: "jx of body `plate`".to_owned(), value: -0.5, unit: " kg·m²" }
        );
        assert_eq!(
            refused(NAMED, "b", -2.0),
            Problem::Negative { what: "damping of link `s1`".to_owned(), value: -2.0, unit: " N·s/m" }
        );
        assert_eq!(
            refused(NAMED, "a", -0.1),
            Problem::Negative {
                what: "size along x of load `l` on body `plate`".to_owned(),
                value: -0.1,
                unit: " m"
            }
        );
        match refused(NAMED, "dxy", 50.0) {
            Problem::InertiaNotPositiveDefinite { body, jx, jy, dxy, product, dxy_squared } => {
                assert_eq!(body, "plate");
                assert!(product <= dxy_squared, "{product} > {dxy_squared}");
                assert_eq!((product, dxy_squared), (jx * jy, dxy * dxy));
                // The base alone is judged first: its own Dxy of 50 is
                // impossible, whatever the load at (0.5, 0.2) adds to the
                // combination.
                assert_eq!(dxy, 50.0);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_sweep_refuses_a_value_as_validation_refuses_the_file_written_with_it() {
        // The same rule, the same words: what `set_parameter` returns is the
        // (first) problem `Model::from_ron` reports for a file with that
        // value; validation goes on to report what follows from it too.
        let cases: &[(&str, &str, f64)] = &[
            (TEXT, "m", -1.0),
            (TEXT, "k", -1.0),
            (TEXT, "k", 0.0),
            (TEXT, "k", 3e20),
            (NAMED, "jx", -0.5),
            (NAMED, "b", -2.0),
            (NAMED, "a", -0.1),
            (NAMED, "dxy", 50.0),
            (NAMED, "m", 0.0),
        ];
        for &(text, name, value) in cases {
            let (model, _) = Model::from_ron("t", text).expect("valid");
            let old = model.parameter(name).expect("a parameter");
            let written =
                text.replacen(&format!("\"{name}\": {old:?}"), &format!("\"{name}\": {value:?}"), 1);
            assert_ne!(written, text, "{name}");
            let errors = Model::from_ron("t", &written).expect_err("an invalid file");
            assert_eq!(refused(text, name, value), errors.0[0].problem, "{name} = {value}: {errors}");
        }
    }

    #[test]
    fn a_valid_value_is_taken() {
        let (mut model, _) = Model::from_ron("t", NAMED).expect("valid");
        model.set_parameter("dxy", -0.3).expect("valid value");
        assert_eq!(model.parameter("dxy"), Some(-0.3));
        assert_eq!(model.bodies[0].base.dxy.value, -0.3);
        let combined = model.bodies[0].mass_properties.dxy;
        assert!((combined - (-0.3 + 5.0 * 10.0 / 15.0 * 0.5 * 0.2)).abs() < 1e-12, "{combined}");
    }
}
