//! What a ranking sorts by.

use std::cmp::Ordering;
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::evaluate::{Evaluation, Metrics};

/// The quantity a ranking sorts by, smallest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SortKey {
    /// Feasibility first (SPEC §8): the configurations that follow the path
    /// ([`Metrics::reachable`](crate::Metrics::reachable): every sample
    /// within the tolerance, joints in their ranges) by cost, then the rest
    /// by their largest error, then by cost.
    Feasible,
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
    pub const ALL: [SortKey; 8] = [
        SortKey::Feasible,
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
            SortKey::Feasible => "feasible",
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
    pub fn value(self, evaluation: &Evaluation) -> Key {
        self.of_metrics(evaluation.metrics(), evaluation.operations_per_step)
    }

    /// The key of a result with these numbers and operation count.
    pub fn of_metrics(self, metrics: &Metrics, operations_per_step: Option<u64>) -> Key {
        match self {
            SortKey::Feasible => Key {
                shortfall_m: if metrics.reachable {
                    0.0
                } else {
                    metrics.max_error_m
                },
                value: metrics.cost,
            },
            SortKey::Cost => Key::of(metrics.cost),
            SortKey::Actuation => Key::of(metrics.cost_terms.actuation),
            SortKey::Inertia => Key::of(metrics.cost_terms.inertia),
            SortKey::Error => Key::of(metrics.cost_terms.error),
            SortKey::MeanError => Key::of(metrics.mean_error_m),
            SortKey::MaxError => Key::of(metrics.max_error_m),
            // Operation counts stay far below 2^53, so the conversion is exact.
            SortKey::Operations => {
                Key::of(operations_per_step.map_or(f64::NAN, |count| count as f64))
            }
        }
    }
}

/// A ranking key, smallest first: by [`Key::shortfall_m`], then by
/// [`Key::value`] ([`compare_keys`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Key {
    /// How far a result falls short of following the path: 0 when it does
    /// (and for every key but [`SortKey::Feasible`]), else its largest
    /// error, m.
    pub shortfall_m: f64,
    /// The quantity sorted by: the cost for [`SortKey::Feasible`].
    pub value: f64,
}

impl Key {
    /// The key of a one-number ordering.
    pub fn of(value: f64) -> Self {
        Self {
            shortfall_m: 0.0,
            value,
        }
    }

    /// A key above every finite one: no result is ruled out by it.
    pub const UNBOUNDED: Key = Key {
        shortfall_m: f64::INFINITY,
        value: f64::INFINITY,
    };
}

impl fmt::Display for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.shortfall_m == 0.0 {
            write!(f, "{}", self.value)
        } else {
            write!(f, "{} (short by {} m)", self.value, self.shortfall_m)
        }
    }
}

/// Compares two ranking keys, lower first: by shortfall, then by value,
/// each with NaN after every number (a configuration whose numbers could
/// not be computed never outranks one whose numbers could). `-0.0` and
/// `0.0` compare equal.
pub fn compare_keys(a: Key, b: Key) -> Ordering {
    compare_numbers(a.shortfall_m, b.shortfall_m).then(compare_numbers(a.value, b.value))
}

/// [`compare_keys`] for one number.
fn compare_numbers(a: f64, b: f64) -> Ordering {
    match (a.is_nan(), b.is_nan()) {
        (false, false) => a.partial_cmp(&b).unwrap_or(Ordering::Equal),
        (true, true) => Ordering::Equal,
        (true, false) => Ordering::Greater,
        (false, true) => Ordering::Less,
    }
}

modik_geometry::impl_names!(SortKey, "sort key");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_ranks_after_infinity() {
        let (nan, inf) = (Key::of(f64::NAN), Key::of(f64::INFINITY));
        assert_eq!(compare_keys(nan, inf), Ordering::Greater);
        assert_eq!(
            compare_keys(Key::of(f64::NEG_INFINITY), nan),
            Ordering::Less
        );
        assert_eq!(compare_keys(Key::of(-0.0), Key::of(0.0)), Ordering::Equal);
    }

    #[test]
    fn a_shortfall_ranks_after_every_value() {
        let follows = Key::of(1e9);
        let falls_short = Key {
            shortfall_m: 1e-6,
            value: 0.0,
        };
        assert_eq!(compare_keys(follows, falls_short), Ordering::Less);
    }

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
