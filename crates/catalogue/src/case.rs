//! One model over one scenario, prepared as the tests and benchmarks need
//! it: the equations, the static equilibrium, every channel and the wheels
//! — the setup twenty test files each wrote out before.

use railmodal_assembly::{StaticEquilibrium, System, static_equilibrium};
use railmodal_model::{Model, Scenario, Signal};
use railmodal_response::{Channel, Measure, Subject, Wheel, channels, wheels};

/// A model over a scenario, with what every response starts from.
#[derive(Clone, Debug)]
pub struct Case {
    /// The model.
    pub model: Model,
    /// The scenario (validated for the model).
    pub scenario: Scenario,
    /// `M q'' + B q' + K q = …`, numerically.
    pub system: System,
    /// The static equilibrium the channels are measured from.
    pub statics: StaticEquilibrium,
    /// Every channel of the model, in the CLI's order.
    pub channels: Vec<Channel>,
    /// Every rail link as a wheel that can lift.
    pub wheels: Vec<Wheel>,
}

impl Case {
    /// The catalogue's model `model` over its scenario `scenario` (file
    /// stems, as [`crate::model`] and [`crate::scenario`] take them).
    ///
    /// # Panics
    /// If a fixture is missing or invalid, or the model has no static
    /// equilibrium.
    pub fn new(model: &str, scenario: &str) -> Self {
        let model = crate::model(model);
        let scenario = crate::scenario(scenario, &model);
        Self::of(model, scenario)
    }

    /// `model` over `scenario`.
    ///
    /// # Panics
    /// If the model has no static equilibrium.
    pub fn of(model: Model, scenario: Scenario) -> Self {
        let system = System::new(&model);
        let statics = static_equilibrium(&model, &system).expect("the model has a static equilibrium");
        let channels = channels(&model, &statics);
        let wheels = wheels(&model, &statics);
        Case { model, scenario, system, statics, channels, wheels }
    }

    /// The scenario's input signals, one per rail link.
    pub fn signals(&self) -> Vec<Signal> {
        self.scenario.signals(&self.model)
    }

    /// The scenario's sample times.
    pub fn times(&self) -> Vec<f64> {
        self.scenario.times().collect()
    }

    /// The channel named `name`.
    ///
    /// # Panics
    /// If the model has none.
    pub fn channel(&self, name: &str) -> &Channel {
        self.channels
            .iter()
            .find(|channel| channel.name == name)
            .unwrap_or_else(|| panic!("no channel `{name}`"))
    }

    /// Every DOF's displacement channel.
    pub fn displacements(&self) -> Vec<Channel> {
        self.channels
            .iter()
            .filter(|channel| {
                channel.measure == Measure::Displacement && matches!(channel.subject, Subject::Dof(_))
            })
            .cloned()
            .collect()
    }
}
