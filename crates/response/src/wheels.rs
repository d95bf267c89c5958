//! The rail links as one-sided contacts: what both time-response paths need
//! to know of a wheel to let it lift off the rail and land again.
//!
//! A rail link is a spring–damper between its upper body and a massless
//! wheelset standing on the rail. Its spring deflection from static
//! equilibrium is `δ = a·q − w` (w the wheel's height, which is the rail's
//! height h while in contact), and its total force, positive in
//! compression, `N = N₀ − k δ − b δ'`. The rail can only push: once N
//! reaches zero the wheel flies, N stays zero, and δ relaxes by
//! `b δ' = N₀ − k δ`. The wheel's rise above the rail is `a·q − h − δ`.
//! `docs/theory.md` ("One-sided wheel–rail contact") derives the rest.

use railmodal_model::Model;

use railmodal_assembly::{Numeric, StaticEquilibrium, link_deflection_row};

/// How the rail links act in a time response.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ContactMode {
    /// A rail link carries only compressive force: a wheel whose force
    /// reaches zero lifts off the rail and flies until it lands again.
    #[default]
    OneSided,
    /// Every wheel stays bonded to its rail (the source's linear model): a
    /// rail link may pull the wheel down with a tensile force.
    Linear,
}

impl ContactMode {
    /// Every mode.
    pub const ALL: [ContactMode; 2] = [ContactMode::OneSided, ContactMode::Linear];

    /// The name used on the command line and in JSON (`one-sided`,
    /// `linear`).
    pub fn as_str(self) -> &'static str {
        match self {
            ContactMode::OneSided => "one-sided",
            ContactMode::Linear => "linear",
        }
    }

    /// What the mode means, in a phrase (a front end's help for its name).
    pub fn description(self) -> &'static str {
        match self {
            ContactMode::OneSided => "A rail link carries only compression: wheels lift and land",
            ContactMode::Linear => "Every wheel stays bonded to its rail (the source's linear model)",
        }
    }
}

impl std::str::FromStr for ContactMode {
    type Err = railmodal_model::UnknownChoice;

    /// `one-sided` or `linear` ([`ContactMode::as_str`]).
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        railmodal_model::parse_choice(text, &ContactMode::ALL, ContactMode::as_str)
    }
}

/// One rail link seen as a wheel that can lift.
#[derive(Clone, Debug, PartialEq)]
pub struct Wheel {
    /// The link's name.
    pub name: String,
    /// The link, by index into [`Model::links`].
    pub link: usize,
    /// Its rail input: the column of Ke and Be, and the index of its
    /// signal.
    pub input: usize,
    /// Stiffness k, N/m.
    pub stiffness: f64,
    /// Damping b, N·s/m.
    pub damping: f64,
    /// `a`: the upper end's vertical displacement per unit of each DOF
    /// (n), so that the link's deflection in contact is `a·q − h`.
    pub row: Vec<f64>,
    /// The static force N₀ (N, positive in compression) at static
    /// equilibrium on level track.
    pub static_force: f64,
}

impl Wheel {
    /// The spring deflection from static equilibrium at which the link
    /// carries no force with its damper at rest, `N₀/k` (m; 0 for a link
    /// without a spring, which carries no static force): where an undamped
    /// link sits in flight, and what a damped one relaxes towards.
    pub fn free_deflection(&self) -> f64 {
        if self.stiffness > 0.0 { self.static_force / self.stiffness } else { 0.0 }
    }

    /// Whether the link has a damper.
    pub fn is_damped(&self) -> bool {
        self.damping > 0.0
    }

    /// The link's deflection in contact, `a·q − h`.
    pub fn contact_deflection(&self, q: &[f64], height: f64) -> f64 {
        self.row.iter().zip(q).map(|(a, q)| a * q).sum::<f64>() - height
    }

    /// The total force of the link in contact, `N₀ − k (a·q − h) − b (a·q' − h')`.
    pub fn contact_force(&self, q: &[f64], velocity: &[f64], height: f64, rate: f64) -> f64 {
        self.static_force
            - self.stiffness * self.contact_deflection(q, height)
            - self.damping * self.contact_deflection(velocity, rate)
    }
}

/// Every rail link of `model` as a [`Wheel`], in input order (the columns
/// of Ke and Be).
pub fn wheels(model: &Model, statics: &StaticEquilibrium) -> Vec<Wheel> {
    let quantities = Numeric::new(model);
    model
        .rail_links()
        .into_iter()
        .enumerate()
        .map(|(input, link)| {
            let spec = &model.links[link];
            Wheel {
                name: spec.name.clone(),
                link,
                input,
                stiffness: spec.stiffness.value,
                damping: spec.damping.value,
                row: link_deflection_row(model, &quantities, link).dofs,
                static_force: statics.links[link].force,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use railmodal_assembly::{System, static_equilibrium};

    #[test]
    fn a_contact_mode_is_read_by_its_name() {
        for mode in ContactMode::ALL {
            assert_eq!(mode.as_str().parse::<ContactMode>(), Ok(mode));
        }
        let refused = "One-sided".parse::<ContactMode>().expect_err("names are exact");
        assert_eq!(refused.to_string(), "`One-sided` is none of \"one-sided\" or \"linear\"");
    }

    /// Each wheel's row and input are the link's: `k a` is its column of
    /// Ke, `b a` its column of Be, and the static forces carry the weight.
    #[test]
    fn wheels_are_the_rail_columns_of_the_input_matrices() {
        for stem in ["wagon-B-damped", "spatial", "quarter"] {
            let model = railmodal_catalogue::model(stem);
            let system = System::new(&model);
            let statics = static_equilibrium(&model, &system).expect("statics");
            let list = wheels(&model, &statics);
            assert_eq!(list.len(), system.inputs.len());
            let total: f64 = list.iter().map(|wheel| wheel.static_force).sum();
            let weight: f64 =
                model.bodies.iter().map(|body| body.mass_properties.mass).sum::<f64>() * model.gravity;
            assert!((total - weight).abs() <= 1e-9 * weight, "{stem}: {total} vs {weight}");
            for wheel in &list {
                assert_eq!(system.inputs[wheel.input], wheel.name);
                for i in 0..system.len() {
                    let (ke, be) =
                        (system.input_stiffness[(i, wheel.input)], system.input_damping[(i, wheel.input)]);
                    assert!((ke - wheel.stiffness * wheel.row[i]).abs() <= 1e-12 * wheel.stiffness.max(1.0));
                    assert!((be - wheel.damping * wheel.row[i]).abs() <= 1e-12 * wheel.damping.max(1.0));
                }
                let deflection = wheel.free_deflection();
                assert!(deflection > 0.0, "{stem}: a loaded wheel's spring is compressed");
            }
        }
    }
}
