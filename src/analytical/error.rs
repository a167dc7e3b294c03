//! Errors of the linear model.

use super::eigen;

/// Errors of the linear model.
#[derive(Debug, thiserror::Error)]
pub enum LinearModelError {
    /// The stiffness matrix of the free coordinates is singular (a body is not supported).
    #[error("vehicle `{vehicle}`: the stiffness matrix is singular: {coordinate} is not held by any element{hint}")]
    Singular {
        /// Vehicle name.
        vehicle: String,
        /// The coordinate found unsupported.
        coordinate: String,
        /// What may be missing (a leading `; `), or empty.
        hint: String,
    },
    /// An option is out of range.
    #[error("invalid option {option}: {value}")]
    InvalidOption {
        /// Option name.
        option: String,
        /// Value given.
        value: f64,
    },
    /// The model has more coordinates than a dense linear model may have
    /// ([`crate::limits::MAX_LINEAR_COORDINATES`]).
    #[error(
        "vehicle `{vehicle}`: {bodies} bodies make {coordinates} coordinates, more than the \
         {limit} a linear model may have (its dense matrices and eigenvalue problem grow with \
         the square and the cube of them: {memory})"
    )]
    TooLarge {
        /// Vehicle name.
        vehicle: String,
        /// Its bodies.
        bodies: usize,
        /// The model's coordinates (6 per body, and the rail inputs).
        coordinates: usize,
        /// The limit.
        limit: usize,
        /// What the eigenvalue problem alone would need, as text.
        memory: String,
    },
    /// The eigenvalue iteration did not converge (see [`eigen`]).
    #[error("vehicle `{vehicle}`: {source}")]
    Eigen {
        /// Vehicle name.
        vehicle: String,
        /// What did not converge.
        source: eigen::NoConvergence,
    },
}
