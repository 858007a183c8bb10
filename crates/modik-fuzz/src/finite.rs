//! "Every number in an `Ok` result is finite", checked on any value through
//! its `Debug` form.
//!
//! Rust prints a non-finite `f64` as `NaN`, `inf` or `-inf` in `Debug`
//! (and in nothing else it prints), so the one walk below covers every
//! result type of the library — nalgebra matrices, nested structs, vectors
//! of samples — without a visitor per type. Text inside string and
//! character literals (labels, names) is skipped, so a module labelled
//! `"inf"` is not a finding.

use std::fmt::{self, Debug};

/// A non-finite number found in a value's `Debug` form.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NonFinite {
    /// The field it stands in: the last `name:` before it (empty at top
    /// level).
    pub field: String,
    /// `NaN`, `inf` or `-inf`.
    pub token: String,
    /// Up to 160 characters of the `Debug` form before it, for the report.
    pub context: String,
}

impl fmt::Display for NonFinite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} in field `{}` (…{})",
            self.token, self.field, self.context
        )
    }
}

/// The first non-finite number in `value`'s `Debug` form, except `+inf` in
/// a field listed in `may_be_infinite` (for numbers documented as infinite
/// in a case, such as a condition number at a singularity). `NaN` is never
/// allowed.
pub fn first_non_finite<T: Debug + ?Sized>(
    value: &T,
    may_be_infinite: &[&str],
) -> Option<NonFinite> {
    first_non_finite_in(&format!("{value:?}"), may_be_infinite)
}

/// [`first_non_finite`] on a `Debug` text.
pub fn first_non_finite_in(text: &str, may_be_infinite: &[&str]) -> Option<NonFinite> {
    let bytes = text.as_bytes();
    let mut field = "";
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            quote @ (b'"' | b'\'') => i = skip_literal(bytes, i, quote),
            b if is_word(b) => {
                let start = i;
                while i < bytes.len() && is_word(bytes[i]) {
                    i += 1;
                }
                let word = &text[start..i];
                let negative = start > 0 && bytes[start - 1] == b'-';
                match word {
                    "NaN" | "inf" => {
                        let token = if negative && word == "inf" {
                            "-inf"
                        } else {
                            word
                        };
                        if token == "inf" && may_be_infinite.contains(&field) {
                            continue;
                        }
                        let from = floor_char_boundary(text, start.saturating_sub(160));
                        return Some(NonFinite {
                            field: field.to_owned(),
                            token: token.to_owned(),
                            context: text[from..start].to_owned(),
                        });
                    }
                    _ => {
                        // `name: value` (not `path::item`).
                        let colon = bytes.get(i) == Some(&b':') && bytes.get(i + 1) != Some(&b':');
                        if colon {
                            field = word;
                        }
                    }
                }
            }
            _ => i += 1,
        }
    }
    None
}

fn is_word(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The index after the literal that opens at `start` with `quote`
/// (backslash escapes honoured).
fn skip_literal(bytes: &[u8], start: usize, quote: u8) -> usize {
    let mut i = start + 1;
    while i < bytes.len() {
        match bytes[i] {
            b'\\' => i += 2,
            b if b == quote => return i + 1,
            _ => i += 1,
        }
    }
    bytes.len()
}

fn floor_char_boundary(text: &str, mut index: usize) -> usize {
    while !text.is_char_boundary(index) {
        index -= 1;
    }
    index
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug)]
    #[allow(dead_code)]
    struct Report {
        label: String,
        cost: f64,
        condition_number: Option<f64>,
        values: Vec<f64>,
    }

    fn report(cost: f64, condition_number: f64, values: Vec<f64>) -> Report {
        Report {
            label: "inf \"NaN\" 'x'".to_owned(),
            cost,
            condition_number: Some(condition_number),
            values,
        }
    }

    #[test]
    fn finite_values_and_words_in_strings_are_not_findings() {
        let value = report(1e308, 2.0, vec![-0.0, 1e-300]);
        assert_eq!(first_non_finite(&value, &[]), None);
    }

    #[test]
    fn nan_and_infinities_are_found_with_their_field() {
        let nan = first_non_finite(&report(f64::NAN, 1.0, vec![]), &[]).map(|f| (f.field, f.token));
        assert_eq!(nan, Some(("cost".to_owned(), "NaN".to_owned())));
        let minus = first_non_finite(&report(0.0, 1.0, vec![1.0, f64::NEG_INFINITY]), &[])
            .map(|f| (f.field, f.token));
        assert_eq!(minus, Some(("values".to_owned(), "-inf".to_owned())));
    }

    #[test]
    fn an_allowed_field_may_be_plus_infinity_only() {
        let allowed = ["condition_number"];
        assert_eq!(
            first_non_finite(&report(0.0, f64::INFINITY, vec![]), &allowed),
            None
        );
        assert!(first_non_finite(&report(0.0, f64::NEG_INFINITY, vec![]), &allowed).is_some());
        assert!(first_non_finite(&report(0.0, f64::NAN, vec![]), &allowed).is_some());
        assert!(first_non_finite(&report(0.0, f64::INFINITY, vec![]), &[]).is_some());
    }
}
