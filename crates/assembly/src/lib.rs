//! # railmodal-assembly
//!
//! The equations of motion of a railmodal model,
//! `M q'' + B q' + K q = Ke h(t) + Be h'(t) + g`, assembled by one generic
//! implementation ([`assemble`]) over any [`Scalar`]: `f64` for numbers, an
//! expression type for formulas of the named parameters. Also the source's
//! normalised form ([`normalise`]), output rows for points and links, the
//! numeric [`System`] and static equilibrium ([`static_equilibrium`]).
//!
//! Architecture invariant: this crate depends on `railmodal-model` only, and
//! does no I/O.

#![deny(missing_docs)]

mod assemble;
mod charpoly;
mod error;
mod expression;
mod matrix;
mod noise;
mod normalise;
mod outputs;
mod quantities;
mod scalar;
mod statics;
mod symbolic;
mod system;
mod vector_state;

pub use assemble::{
    Assembled, OutputRow, assemble, link_deflection_row, point_row, rail_column, sensor_rail_column,
    sensor_row,
};
pub use charpoly::{OverBudget, PENCIL_LIMIT, characteristic_polynomial, pencil_determinant};
pub use error::AssemblyError;
pub use expression::{Expression, Monomial, ParseError};
pub use matrix::Matrix;
pub use noise::{EIGEN_NOISE_FACTOR, eigen_noise_floor};
pub use normalise::{Normalised, normalise};
pub use outputs::{NamedOutput, OutputKind, named_output, output_names};
pub use quantities::{Numeric, Quantities};
pub use scalar::Scalar;
pub use statics::{LinkLoad, StaticEquilibrium, static_equilibrium};
pub use symbolic::{
    ClosedFormPolynomial, Derived, Keep, MAX_TERM_BUDGET, SymbolInfo, Symbolic, SymbolicAssembly,
    TERM_BUDGET, derived_symbol,
};
pub use system::System;
pub use vector_state::clear_upper_vector_state;
