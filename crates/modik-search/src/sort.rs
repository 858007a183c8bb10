//! What a ranking sorts by.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::evaluate::Evaluation;

/// The quantity a ranking sorts by, smallest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SortKey {
    /// The weighted cost [`Metrics::cost`](crate::Metrics::cost).
    Cost,
    /// The actuation term.
    Actuation,
    /// The inertia penalty.
    Inertia,
    /// The path-error term of the cost.
    Error,
    /// The mean path error (Eq. (10)).
    MeanError,
    /// The largest path error.
    MaxError,
    /// Operations per step (configurations without a count last).
    Operations,
}

impl SortKey {
    /// Every key, in the order the command line lists them.
    pub const ALL: [SortKey; 7] = [
        SortKey::Cost,
        SortKey::Actuation,
        SortKey::Inertia,
        SortKey::Error,
        SortKey::MeanError,
        SortKey::MaxError,
        SortKey::Operations,
    ];

    /// The name used on the command line and in JSON (`mean-error`).
    pub fn name(self) -> &'static str {
        match self {
            SortKey::Cost => "cost",
            SortKey::Actuation => "actuation",
            SortKey::Inertia => "inertia",
            SortKey::Error => "error",
            SortKey::MeanError => "mean-error",
            SortKey::MaxError => "max-error",
            SortKey::Operations => "operations",
        }
    }

    /// The key of `evaluation`, from its verified numbers where it has them
    /// ([`Evaluation::metrics`]); NaN when it has none, which ranks last.
    pub fn value(self, evaluation: &Evaluation) -> f64 {
        let metrics = evaluation.metrics();
        match self {
            SortKey::Cost => metrics.cost,
            SortKey::Actuation => metrics.cost_terms.actuation,
            SortKey::Inertia => metrics.cost_terms.inertia,
            SortKey::Error => metrics.cost_terms.error,
            SortKey::MeanError => metrics.mean_error_m,
            SortKey::MaxError => metrics.max_error_m,
            // Operation counts stay far below 2^53, so the conversion is exact.
            SortKey::Operations => evaluation
                .operations_per_step
                .map_or(f64::NAN, |count| count as f64),
        }
    }
}

impl fmt::Display for SortKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not a [`SortKey`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown sort key '{name}' (expected one of cost, actuation, inertia, error, mean-error, max-error, operations)"
)]
pub struct UnknownSortKey {
    /// The name given.
    pub name: String,
}

impl FromStr for SortKey {
    type Err = UnknownSortKey;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        SortKey::ALL
            .into_iter()
            .find(|key| key.name() == name)
            .ok_or_else(|| UnknownSortKey {
                name: name.to_owned(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for key in SortKey::ALL {
            assert_eq!(key.name().parse::<SortKey>(), Ok(key));
        }
    }

    #[test]
    fn an_unknown_name_is_named_in_the_message() {
        let error = "speed".parse::<SortKey>().expect_err("not a key");
        let message = error.to_string();
        assert!(message.contains("'speed'"), "{message}");
        for key in SortKey::ALL {
            assert!(message.contains(key.name()), "{message} lacks {key}");
        }
    }
}
