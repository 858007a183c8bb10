//! Summary rows and their verdicts, computed from the numbers.
//!
//! Every number the paper reports becomes one [`SummaryRow`] with modik's
//! value beside it; extra numbers an artifact adds (a spec bound, a fitted
//! slope) get rows too. The verdict is never written by hand: it comes from
//! [`SummaryRow::against_paper`] or [`SummaryRow::against_spec`].

use serde::Serialize;

/// Relative tolerance for comparing modik with a number printed in the paper:
/// the paper's numbers come from a loosely specified method (SPEC §2,
/// SPEC §4 and SPEC §5 each fix a reading), so agreement to 5 % is taken as reproduction. Applied
/// uniformly to every paper number; never adjusted per quantity.
pub const PAPER_REL_TOL: f64 = 0.05;

/// The outcome of comparing modik's number with the paper's (SPEC §9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Within the stated tolerance.
    Reproduced,
    /// Outside the tolerance, but the qualitative behaviour the number
    /// illustrates (an ordering, a sign, a convergence order) agrees.
    Trend,
    /// No usable comparison: the paper gives no usable number or the method is
    /// ill-posed, or modik produced no finite value.
    NotReproducible,
    /// Outside the tolerance and the trend does not agree either.
    Differs,
}

impl Verdict {
    /// The name written in `summary.json` and `REPORT.md`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Reproduced => "reproduced",
            Self::Trend => "trend",
            Self::NotReproducible => "not_reproducible",
            Self::Differs => "differs",
        }
    }

    /// Every verdict, in report order.
    pub const ALL: [Self; 4] = [
        Self::Reproduced,
        Self::Trend,
        Self::NotReproducible,
        Self::Differs,
    ];
}

/// A number taken from the paper.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperValue {
    value: f64,
    tolerance: f64,
    source: String,
}

impl PaperValue {
    /// A number as printed in the paper, e.g. `"0.1609"`. The tolerance is the
    /// larger of [`PAPER_REL_TOL`] relative and half a unit of the last printed
    /// digit (the paper rounded: `0.0016` stands for `[0.00155, 0.00165]`).
    ///
    /// # Panics
    ///
    /// If `printed` is not a decimal number (a typo in an artifact module).
    #[track_caller]
    pub fn printed(printed: &str, source: &str) -> Self {
        let value: f64 = printed
            .parse()
            .unwrap_or_else(|_| panic!("paper value `{printed}` is not a number"));
        let decimals = printed
            .split_once('.')
            .map_or(0, |(_, fraction)| fraction.len());
        let half_unit = 0.5 * 10_f64.powi(-i32::try_from(decimals).unwrap_or(i32::MAX));
        Self {
            value,
            tolerance: half_unit.max(PAPER_REL_TOL * value.abs()),
            source: format!("{source}, printed {printed}"),
        }
    }

    /// A number derived from the paper's printed numbers (e.g. the slope their
    /// ratio implies); tolerance [`PAPER_REL_TOL`] relative.
    pub fn derived(value: f64, how: &str) -> Self {
        Self {
            value,
            tolerance: PAPER_REL_TOL * value.abs(),
            source: format!("derived: {how}"),
        }
    }

    /// The number.
    pub fn value(&self) -> f64 {
        self.value
    }
}

/// A qualitative check that upgrades an out-of-tolerance number from
/// `differs` to `trend` when it holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Trend {
    /// Whether modik's data show the behaviour.
    pub holds: bool,
    /// What was checked, with the numbers (e.g. "fitted slope 1.01 ≈ 1").
    pub description: String,
}

/// One line of `summary.json`: a number the paper reports (or an extra number
/// an artifact adds) with modik's value and the computed verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SummaryRow {
    /// The artifact id (filled in by the runner).
    pub artifact: String,
    /// What the number is, snake_case (`first_order_mean_error_dt_0.1`).
    pub quantity: String,
    /// The paper's value, if it reports one.
    pub paper: Option<f64>,
    /// modik's value, if it produced a finite one.
    pub ours: Option<f64>,
    /// SI unit of `paper`, `ours` and `tolerance` (`"1"` if dimensionless).
    pub unit: String,
    /// Absolute tolerance of the comparison, in `unit`.
    pub tolerance: Option<f64>,
    /// The computed verdict.
    pub verdict: Verdict,
    /// Why, with the numbers.
    pub reason: String,
}

impl SummaryRow {
    /// Compares modik's `ours` with the paper's value: `reproduced` within the
    /// tolerance, else `trend` if `trend` holds, else `differs`;
    /// `not_reproducible` if `ours` is not finite.
    pub fn against_paper(
        quantity: &str,
        unit: &str,
        ours: f64,
        paper: &PaperValue,
        trend: Option<Trend>,
    ) -> Self {
        let (verdict, reason) = compare(
            ours,
            ("paper", paper.value),
            paper.tolerance,
            unit,
            trend.as_ref(),
        );
        Self {
            artifact: String::new(),
            quantity: quantity.to_owned(),
            paper: Some(paper.value),
            ours: ours.is_finite().then_some(ours),
            unit: unit.to_owned(),
            tolerance: Some(paper.tolerance),
            verdict,
            reason: format!("{reason} ({})", paper.source),
        }
    }

    /// A number the paper does not report, compared with the value the spec
    /// states (`section`, e.g. "SPEC §2: exact mode ≤ 1e-12 m"): `reproduced`
    /// when `|ours − expected| ≤ tolerance`, otherwise `differs`. `paper` is
    /// `null` in the summary.
    pub fn against_spec(
        quantity: &str,
        unit: &str,
        ours: f64,
        expected: f64,
        tolerance: f64,
        section: &str,
    ) -> Self {
        let (verdict, reason) = compare(ours, ("expected", expected), tolerance, unit, None);
        Self {
            artifact: String::new(),
            quantity: quantity.to_owned(),
            paper: None,
            ours: ours.is_finite().then_some(ours),
            unit: unit.to_owned(),
            tolerance: Some(tolerance),
            verdict,
            reason: format!(
                "no paper value; expected {} ({section}); {reason}",
                with_unit(Some(expected), unit)
            ),
        }
    }

    /// `|ours − paper| / |paper|`, if both exist and the paper's value is not 0.
    pub fn relative_difference(&self) -> Option<f64> {
        match (self.ours, self.paper) {
            (Some(ours), Some(paper)) if paper != 0.0 => Some((ours - paper).abs() / paper.abs()),
            _ => None,
        }
    }
}

/// A number with five significant digits, plain for moderate magnitudes and
/// scientific otherwise.
pub fn number(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return value.to_string();
    }
    let magnitude = value.abs().log10().floor();
    if (-3.0..5.0).contains(&magnitude) {
        let decimals = usize::try_from((4.0 - magnitude) as i64).unwrap_or(0);
        format!("{value:.decimals$}")
    } else {
        format!("{value:.4e}")
    }
}

/// [`number`] followed by the unit (none for the dimensionless `"1"`); `—`
/// for no value.
pub fn with_unit(value: Option<f64>, unit: &str) -> String {
    match value {
        None => "—".to_owned(),
        Some(value) if unit == "1" => number(value),
        Some(value) => format!("{} {unit}", number(value)),
    }
}

fn compare(
    ours: f64,
    (reference_name, reference): (&str, f64),
    tolerance: f64,
    unit: &str,
    trend: Option<&Trend>,
) -> (Verdict, String) {
    if !ours.is_finite() {
        return (
            Verdict::NotReproducible,
            format!("modik produced no finite value ({ours})"),
        );
    }
    let difference = (ours - reference).abs();
    let within = format!(
        "|ours − {reference_name}| = {}",
        with_unit(Some(difference), unit)
    );
    let tolerance_text = with_unit(Some(tolerance), unit);
    if difference <= tolerance {
        return (
            Verdict::Reproduced,
            format!("{within} ≤ tolerance {tolerance_text}"),
        );
    }
    let beyond = format!("{within} > tolerance {tolerance_text}");
    match trend {
        Some(trend) if trend.holds => (
            Verdict::Trend,
            format!("{beyond}; trend holds: {}", trend.description),
        ),
        Some(trend) => (
            Verdict::Differs,
            format!("{beyond}; trend fails: {}", trend.description),
        ),
        None => (Verdict::Differs, beyond),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trend(holds: bool) -> Option<Trend> {
        Some(Trend {
            holds,
            description: "slope 1.0 ≈ 1".to_owned(),
        })
    }

    #[test]
    fn printed_values_carry_their_rounding_and_the_relative_tolerance() {
        let coarse = PaperValue::printed("0.0016", "Fig. 4");
        // 5 % of 0.0016 = 8e-5 exceeds the half unit 5e-5.
        assert!((coarse.tolerance - 8e-5).abs() < 1e-18);
        let fine = PaperValue::printed("12", "Table 3");
        assert!((fine.tolerance - 0.6).abs() < 1e-15);
        let tiny = PaperValue::printed("0.00001", "Table 4");
        assert!((tiny.tolerance - 5e-6).abs() < 1e-20, "{}", tiny.tolerance);
        assert!(coarse.source.contains("Fig. 4") && coarse.source.contains("0.0016"));
    }

    #[test]
    fn within_tolerance_is_reproduced_whatever_the_trend() {
        let paper = PaperValue::printed("0.0016", "Fig. 4");
        for trend in [None, trend(true), trend(false)] {
            let row = SummaryRow::against_paper("e", "m", 0.00157, &paper, trend);
            assert_eq!(row.verdict, Verdict::Reproduced, "{}", row.reason);
        }
    }

    #[test]
    fn beyond_tolerance_is_trend_or_differs_by_the_trend_check() {
        let paper = PaperValue::printed("0.1609", "Fig. 4");
        let outside = 0.1609 * (1.0 + 2.0 * PAPER_REL_TOL);
        let with_trend = SummaryRow::against_paper("e", "m", outside, &paper, trend(true));
        assert_eq!(with_trend.verdict, Verdict::Trend);
        assert!(
            with_trend.reason.contains("trend holds: slope"),
            "{}",
            with_trend.reason
        );
        let against = SummaryRow::against_paper("e", "m", outside, &paper, trend(false));
        assert_eq!(against.verdict, Verdict::Differs);
        assert!(against.reason.contains("trend fails"), "{}", against.reason);
        let plain = SummaryRow::against_paper("e", "m", outside, &paper, None);
        assert_eq!(plain.verdict, Verdict::Differs);
        let relative = plain.relative_difference().expect("both values present");
        assert!((relative - 2.0 * PAPER_REL_TOL).abs() < 1e-12);
    }

    #[test]
    fn a_non_finite_value_is_not_reproducible() {
        let paper = PaperValue::derived(1.0, "slope");
        let row = SummaryRow::against_paper("slope", "1", f64::NAN, &paper, trend(true));
        assert_eq!(row.verdict, Verdict::NotReproducible);
        assert_eq!(row.ours, None);
        assert_eq!(row.relative_difference(), None);
    }

    #[test]
    fn spec_rows_have_no_paper_value_and_check_the_bound() {
        let met = SummaryRow::against_spec("exact", "m", 3e-16, 0.0, 1e-12, "SPEC §2");
        assert_eq!((met.verdict, met.paper), (Verdict::Reproduced, None));
        assert!(met.reason.starts_with("no paper value"), "{}", met.reason);
        let missed = SummaryRow::against_spec("exact", "m", 2e-12, 0.0, 1e-12, "SPEC §2");
        assert_eq!(missed.verdict, Verdict::Differs);
    }

    #[test]
    fn numbers_have_five_significant_digits() {
        assert_eq!(number(0.1609), "0.16090");
        assert_eq!(number(546.3976), "546.40");
        assert_eq!(number(0.0016), "0.0016000");
        assert_eq!(number(3.1e-16), "3.1000e-16");
        assert_eq!(number(0.0), "0");
        assert_eq!(with_unit(Some(1.0), "1"), "1.0000");
        assert_eq!(with_unit(Some(0.5), "m"), "0.50000 m");
        assert_eq!(with_unit(None, "m"), "—");
    }

    #[test]
    fn verdicts_serialize_as_the_documented_names() {
        for verdict in Verdict::ALL {
            let json = serde_json::to_string(&verdict).expect("a unit variant serializes");
            assert_eq!(json, format!("\"{}\"", verdict.as_str()));
        }
    }
}
