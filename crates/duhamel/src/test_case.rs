//! One catalogue case prepared for the unit tests: model, scenario,
//! equations, basis, every channel and the wheels (from the statics).

use railmodal_assembly::{System, static_equilibrium};
use railmodal_catalogue as catalogue;
use railmodal_model::{Model, Scenario, Signal};
use railmodal_response::{Channel, Wheel, channels, wheels};

use crate::basis::ModalBasis;

pub(crate) struct Case {
    pub(crate) model: Model,
    pub(crate) scenario: Scenario,
    pub(crate) system: System,
    pub(crate) basis: ModalBasis,
    pub(crate) channels: Vec<Channel>,
    pub(crate) wheels: Vec<Wheel>,
}

impl Case {
    /// The catalogue's model `model` over its scenario `scenario`.
    pub(crate) fn new(model: &str, scenario: &str) -> Self {
        let model = catalogue::model(model);
        let scenario = catalogue::scenario(scenario, &model);
        let system = System::new(&model);
        let statics = static_equilibrium(&model, &system).expect("statics");
        let basis = ModalBasis::new(&system).expect("basis");
        let channels = channels(&model, &statics);
        let wheels = wheels(&model, &statics);
        Case { model, scenario, system, basis, channels, wheels }
    }

    /// The scenario's input signals.
    pub(crate) fn signals(&self) -> Vec<Signal> {
        self.scenario.signals(&self.model)
    }
}
