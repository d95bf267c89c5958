//! Numerical failures of assembly and static analysis.

/// What can go wrong once a valid model is assembled.
///
/// A variant about one part of the model names its body, so that a caller
/// holding the file's text can point at it (`railmodal_model::locate_body`);
/// one about the matrix as a whole names none ([`AssemblyError::body`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AssemblyError {
    /// A DOF has no stiffness at all: no spring acts on it.
    #[error("nothing holds {dof}: no spring acts on it, so the stiffness matrix is singular")]
    UnheldDof {
        /// The DOF name, `<body>.<dof>`.
        dof: String,
        /// The body, by index into the model's bodies.
        body: usize,
    },
    /// The stiffness matrix is singular: some combination of DOFs can move
    /// without deflecting any spring (a mechanism).
    #[error(
        "the stiffness matrix is singular: the motion {motion} deflects no spring \
         (smallest scaled eigenvalue {smallest:.2e}, largest {largest:.2e})"
    )]
    SingularStiffness {
        /// The free motion, described by its largest DOF components.
        motion: String,
        /// The body with the largest share of the free motion.
        body: usize,
        /// The smallest eigenvalue of the Jacobi-scaled stiffness matrix.
        smallest: f64,
        /// The largest eigenvalue of the Jacobi-scaled stiffness matrix.
        largest: f64,
    },
    /// No motion is free (every scaled eigenvalue of the stiffness matrix
    /// is above rounding), but the smallest is so small against the largest
    /// (stiffnesses about 10¹² apart, or a spring almost where another
    /// acts) that a solve would keep only a few digits, or its Cholesky
    /// factorisation failed: the matrix as a whole is too ill-conditioned,
    /// and no body is to blame.
    #[error(
        "the stiffness matrix is too ill-conditioned to solve accurately: its scaled eigenvalues run \
         from {smallest:.2e} to {largest:.2e}, a ratio beyond what a double resolves with digits to spare"
    )]
    IllConditionedStiffness {
        /// The smallest eigenvalue of the Jacobi-scaled stiffness matrix.
        smallest: f64,
        /// The largest eigenvalue of the Jacobi-scaled stiffness matrix.
        largest: f64,
    },
    /// An eigen decomposition did not converge.
    #[error("the eigen solver did not converge on the {what}")]
    NoConvergence {
        /// Which matrix.
        what: &'static str,
    },
    /// Two symbols of a symbolic assembly would have the same name.
    #[error("the symbol `{symbol}` would stand for both the {first} and the {second}")]
    SymbolClash {
        /// The symbol.
        symbol: String,
        /// What it stands for first.
        first: String,
        /// What else would have the same name.
        second: String,
    },
    /// A name to keep symbolic is neither a parameter nor a derived symbol.
    #[error("`{name}` is not a parameter or a derived body quantity of the model")]
    UnknownSymbol {
        /// The name asked for.
        name: String,
        /// The names that exist.
        known: Vec<String>,
    },
    /// The closed-form polynomial expands at most `limit` DOFs (one minor
    /// per subset of columns).
    #[error("the closed-form frequency polynomial expands at most {limit} DOFs; the model has {dofs}")]
    TooManyDofs {
        /// The model's DOFs.
        dofs: usize,
        /// The most the expansion takes.
        limit: usize,
    },
    /// A term budget larger than memory can hold.
    #[error(
        "a budget of {budget} terms is more than the expansion may hold ({limit}: each term is a \
         rational coefficient and its exponents, about 270 bytes)"
    )]
    BudgetTooLarge {
        /// The budget asked for.
        budget: usize,
        /// The largest budget taken.
        limit: usize,
    },
    /// A closed-form result would have more terms than the budget.
    #[error(
        "the closed-form frequency polynomial needs more than {budget} terms \
         (it held {terms} after expanding {rows_done} of {rows} rows)"
    )]
    OverBudget {
        /// The budget.
        budget: usize,
        /// The terms held when the expansion stopped.
        terms: usize,
        /// The rows expanded by then.
        rows_done: usize,
        /// The rows (DOFs) in all.
        rows: usize,
    },
}

impl AssemblyError {
    /// The body the error is about, by index into the model's bodies: the
    /// body of an unheld DOF, the body with the largest share of a free
    /// motion; `None` where no one body is at fault.
    pub fn body(&self) -> Option<usize> {
        match self {
            AssemblyError::UnheldDof { body, .. } | AssemblyError::SingularStiffness { body, .. } => {
                Some(*body)
            }
            AssemblyError::IllConditionedStiffness { .. }
            | AssemblyError::NoConvergence { .. }
            | AssemblyError::SymbolClash { .. }
            | AssemblyError::UnknownSymbol { .. }
            | AssemblyError::TooManyDofs { .. }
            | AssemblyError::BudgetTooLarge { .. }
            | AssemblyError::OverBudget { .. } => None,
        }
    }
}
