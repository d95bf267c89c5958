//! One catalogue case prepared for the unit tests ([`catalogue::Case`]:
//! model, scenario, equations, every channel and the wheels), with its
//! modal basis.

use railmodal_catalogue as catalogue;

use crate::basis::ModalBasis;

pub(crate) struct Case {
    prepared: catalogue::Case,
    pub(crate) basis: ModalBasis,
}

impl Case {
    /// The catalogue's model `model` over its scenario `scenario`.
    pub(crate) fn new(model: &str, scenario: &str) -> Self {
        let prepared = catalogue::Case::new(model, scenario);
        let basis = ModalBasis::new(&prepared.system).expect("basis");
        Case { prepared, basis }
    }
}

impl std::ops::Deref for Case {
    type Target = catalogue::Case;

    fn deref(&self) -> &catalogue::Case {
        &self.prepared
    }
}
