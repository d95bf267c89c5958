//! The numeric system: the assembled matrices as faer matrices, with the
//! names of their rows and input columns.

use faer::Mat;
use railmodal_model::Model;

use crate::assemble::{Assembled, assemble};
use crate::normalise::{Normalised, normalise};
use crate::quantities::Numeric;

/// `M q'' + B q' + K q = Ke h(t) + Be h'(t) + g`, numerically.
#[derive(Clone, Debug)]
pub struct System {
    /// DOF names, the rows of every matrix.
    pub dofs: Vec<String>,
    /// Names of the rail links, the columns of Ke and Be.
    pub inputs: Vec<String>,
    /// M.
    pub mass: Mat<f64>,
    /// B.
    pub damping: Mat<f64>,
    /// K.
    pub stiffness: Mat<f64>,
    /// Ke.
    pub input_stiffness: Mat<f64>,
    /// Be.
    pub input_damping: Mat<f64>,
    /// The generalised force of gravity.
    pub gravity: Vec<f64>,
    /// K and B of the links between bodies alone, assembled on their own:
    /// a regime with wheels off the rail adds the wheels in contact to
    /// these rather than subtracting the flying ones from K and B, which
    /// would cancel a stiff wheel's terms down to rounding (a 10⁹ stiffness
    /// ratio left a spurious ω² of −6·10⁻⁷ rad²/s² for a free motion).
    pub body_links: (Mat<f64>, Mat<f64>),
    /// The same matrices in the assembly's own type (for printing and the
    /// normalised form).
    pub assembled: Assembled<f64>,
}

impl System {
    /// Assembles the numeric system of `model`.
    pub fn new(model: &Model) -> Self {
        Self::from_assembled(model, assemble(model, &Numeric::new(model)))
    }

    /// The numeric system of `model` from its already assembled matrices.
    pub fn from_assembled(model: &Model, assembled: Assembled<f64>) -> Self {
        let n = model.dofs.len();
        let quantities = Numeric::new(model);
        let (mut stiffness, mut damping) = (Mat::<f64>::zeros(n, n), Mat::<f64>::zeros(n, n));
        for (index, link) in model.links.iter().enumerate().filter(|(_, link)| link.rail().is_none()) {
            let row = crate::assemble::link_deflection_row(model, &quantities, index).dofs;
            let nonzero: Vec<usize> = (0..n).filter(|&i| row[i] != 0.0).collect();
            for &i in &nonzero {
                for &j in &nonzero {
                    stiffness[(i, j)] += link.stiffness.value * row[i] * row[j];
                    damping[(i, j)] += link.damping.value * row[i] * row[j];
                }
            }
        }
        System {
            body_links: (stiffness, damping),
            dofs: model.dof_names(),
            inputs: model.rail_links().into_iter().map(|index| model.links[index].name.clone()).collect(),
            mass: assembled.mass.to_faer(),
            damping: assembled.damping.to_faer(),
            stiffness: assembled.stiffness.to_faer(),
            input_stiffness: assembled.input_stiffness.to_faer(),
            input_damping: assembled.input_damping.to_faer(),
            gravity: assembled.gravity.clone(),
            assembled,
        }
    }

    /// The number of DOFs.
    pub fn len(&self) -> usize {
        self.dofs.len()
    }

    /// Whether the system has no DOFs (never, for a validated model).
    pub fn is_empty(&self) -> bool {
        self.dofs.is_empty()
    }

    /// Whether any link has a damper.
    pub fn is_damped(&self) -> bool {
        (0..self.len()).any(|i| self.assembled.damping.row(i).iter().any(|&entry| entry != 0.0))
    }

    /// The source's normalised form `(E+S), D B, D K, D Ke, D Be`.
    pub fn normalised(&self) -> Normalised<f64> {
        normalise(&self.assembled)
    }
}
