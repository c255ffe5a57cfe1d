//! The one error type of the library. Every message names the argument and the bad value, so a
//! designer (or a C caller reading `decayfab_last_error_message`) knows what to change.

use std::fmt;

/// Result alias used throughout the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// What went wrong. Variants map one-to-one onto the stable C status codes.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// An argument is outside its domain (wrong count, bad geometry, unknown option...).
    InvalidArgument { argument: String, message: String },
    /// A number is NaN or infinite.
    NonFinite { argument: String, value: f64 },
    /// A number or count lies outside its documented range.
    OutOfRange { argument: String, value: f64, min: f64, max: f64 },
    /// Reading or writing a file failed.
    Io { path: String, message: String },
    /// A file was read but its content is not a supported or valid format.
    Format { path: String, message: String },
    /// A progress callback asked to stop.
    Cancelled,
    /// An invariant of the library itself broke; this is a bug.
    Internal(String),
}

impl Error {
    /// `InvalidArgument` with a formatted message.
    pub fn invalid(argument: impl Into<String>, message: impl Into<String>) -> Self {
        Error::InvalidArgument { argument: argument.into(), message: message.into() }
    }
    /// `OutOfRange` for `value` outside `[min, max]`.
    pub fn out_of_range(argument: impl Into<String>, value: f64, min: f64, max: f64) -> Self {
        Error::OutOfRange { argument: argument.into(), value, min, max }
    }
    /// `Io` from a std error.
    pub fn io(path: impl Into<String>, err: impl fmt::Display) -> Self {
        Error::Io { path: path.into(), message: err.to_string() }
    }
    /// `Format` error for a file whose content is unusable.
    pub fn format(path: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Format { path: path.into(), message: message.into() }
    }
    /// The same error with `prefix` put before the argument name (e.g. `options.`), for
    /// errors of a nested options struct; errors without an argument are returned unchanged.
    pub fn prefixed(self, prefix: &str) -> Self {
        match self {
            Error::InvalidArgument { argument, message } => Error::InvalidArgument { argument: format!("{prefix}{argument}"), message },
            Error::NonFinite { argument, value } => Error::NonFinite { argument: format!("{prefix}{argument}"), value },
            Error::OutOfRange { argument, value, min, max } => {
                Error::OutOfRange { argument: format!("{prefix}{argument}"), value, min, max }
            }
            other => other,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidArgument { argument, message } => write!(f, "invalid argument `{argument}`: {message}"),
            Error::NonFinite { argument, value } => write!(f, "argument `{argument}` is not finite ({value})"),
            Error::OutOfRange { argument, value, min, max } => {
                write!(f, "argument `{argument}` = {value} is outside [{min}, {max}]")
            }
            Error::Io { path, message } => write!(f, "I/O error on `{path}`: {message}"),
            Error::Format { path, message } => write!(f, "bad file `{path}`: {message}"),
            Error::Cancelled => write!(f, "cancelled by the progress callback"),
            Error::Internal(m) => write!(f, "internal error (a bug in decayfab): {m}"),
        }
    }
}

impl std::error::Error for Error {}

/// Fails with `NonFinite` unless `value` is finite. `argument` is only formatted on failure, so
/// per-element checks in hot loops pass `format_args!(..)` and allocate nothing.
pub fn check_finite(argument: impl std::fmt::Display, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { argument: argument.to_string(), value })
    }
}

/// Fails with `NonFinite` on the first point of `points` with a non-finite coordinate, naming
/// it `{argument}[i]` and giving that coordinate (in parallel; the lowest index is reported).
pub fn check_finite_points(argument: impl std::fmt::Display, points: &[glam::DVec2]) -> Result<()> {
    use rayon::prelude::*;
    match points.par_iter().with_min_len(1 << 14).position_first(|p| !p.is_finite()) {
        None => Ok(()),
        Some(i) => {
            let p = points[i];
            Err(Error::NonFinite { argument: format!("{argument}[{i}]"), value: if p.x.is_finite() { p.y } else { p.x } })
        }
    }
}

/// Fails unless `value` is finite and in `[min, max]`.
pub fn check_range(argument: impl std::fmt::Display, value: f64, min: f64, max: f64) -> Result<f64> {
    check_finite(&argument, value)?;
    if value < min || value > max {
        return Err(Error::out_of_range(argument.to_string(), value, min, max));
    }
    Ok(value)
}

/// Fails unless `value` is finite and strictly positive.
pub fn check_positive(argument: &str, value: f64) -> Result<f64> {
    check_finite(argument, value)?;
    if value <= 0.0 {
        return Err(Error::invalid(argument, format!("must be > 0, got {value}")));
    }
    Ok(value)
}
