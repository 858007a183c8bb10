#![doc = include_str!("../README.md")]

mod data;

use modik_geometry::{Chain, Pose, translation};
use modik_modular::{Configuration, ModularRobot};
use modik_search::{Evaluation, Evaluator, Method, Metrics};
use nalgebra::{Point3, Vector3};

pub use data::MAX_DRAWN_SAMPLES;

/// The page's script: the renderer, the controls and the side panel. The
/// repository's own code, embedded whole in every page.
const SCRIPT: &str = include_str!("view.js");

/// The page around the script: the layout, the style and two markers,
/// `@TITLE@` and `@DATA@`, that [`page`] fills in.
const TEMPLATE: &str = include_str!("page.html");

/// Everything that can go wrong when building a page.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The run has no sample.
    #[error("the run has no sample to draw")]
    NoSamples,
    /// Two per-sample series of the run differ in length.
    #[error("the run has {expected} targets but {found} {what}")]
    Length {
        /// The series that differs: `tool positions`, `errors`, `joint rows`
        /// or `time stamps`.
        what: &'static str,
        /// The number of targets.
        expected: usize,
        /// Its length.
        found: usize,
    },
    /// The waypoints are not one list per joint and one for the tool.
    #[error("the chain has {dof} joints, so it needs {} waypoint lists, not {found}", dof + 1)]
    Waypoints {
        /// The chain's degrees of freedom.
        dof: usize,
        /// The number of lists given.
        found: usize,
    },
    /// The off-path tolerance is negative or not finite.
    #[error("the off-path tolerance {value} m must be finite and non-negative")]
    Tolerance {
        /// The value given, m.
        value: f64,
    },
    /// A number of the run is not finite.
    #[error("{what} at sample {sample} is {value}, which cannot be drawn")]
    NonFinite {
        /// The quantity: `target`, `tool position`, `error` or `joint value`.
        what: &'static str,
        /// The sample.
        sample: usize,
        /// The value.
        value: f64,
    },
    /// The evaluation of the configuration failed.
    #[error(transparent)]
    Search(#[from] modik_search::Error),
    /// The page's data could not be written as JSON.
    #[error("cannot write the page's data: {0}")]
    Json(#[from] serde_json::Error),
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;

/// One row of the page's side panel: a label and its value, or a heading
/// when the value is empty.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct PanelRow {
    /// What the row shows.
    pub label: String,
    /// Its value (empty for a heading).
    pub value: String,
}

impl PanelRow {
    /// A row `label: value`.
    pub fn new(label: impl Into<String>, value: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            value: value.into(),
        }
    }

    /// A heading.
    pub fn heading(label: impl Into<String>) -> Self {
        Self::new(label, "")
    }
}

/// A chain's run along its targets: what the page draws.
#[derive(Debug, Clone, Copy)]
pub struct Run<'a> {
    /// The chain that followed the targets; its tool frame's origin is the
    /// point that follows them.
    pub chain: &'a Chain,
    /// Fixed points drawn inside the chain's fixed transforms: list `i`
    /// (for `i < dof`) holds poses relative to the frame of joint `i − 1`
    /// after its motion (the base for `i = 0`) that the link to joint `i`
    /// passes through, list `dof` those on the way to the tool. Empty: the
    /// links are straight from frame to frame ([`modular_waypoints`] gives a
    /// configuration's end effectors and slots).
    pub waypoints: &'a [Vec<Pose>],
    /// One target per sample, base frame, m.
    pub targets: &'a [Point3<f64>],
    /// The joint values, sample-major (`dof` values per sample), m or rad.
    pub joint_values: &'a [f64],
    /// The tool's position per sample, m.
    pub achieved: &'a [Point3<f64>],
    /// `|target − achieved|` per sample, m.
    pub errors_m: &'a [f64],
    /// A sample whose error exceeds this is off the path, m.
    pub tolerance_m: f64,
    /// The path's time stamps, when it has them.
    pub times: Option<&'a [f64]>,
}

/// The waypoints of a configuration's chain ([`Run::waypoints`]): each
/// module's end effector, so that a link runs from a module's last joint
/// to its end effector and on through the next slot.
pub fn modular_waypoints(robot: &ModularRobot) -> Vec<Vec<Pose>> {
    let modules = robot.modules();
    let mut waypoints = vec![Vec::new(); robot.dof() + 1];
    for (position, module) in modules.iter().enumerate() {
        let end = *module.end_effector_m();
        if end == Vector3::zeros() {
            continue;
        }
        let next = if position + 1 < modules.len() {
            robot.joints_of(position + 1).start
        } else {
            robot.dof()
        };
        waypoints[next].push(translation(end));
    }
    waypoints
}

/// The page of `run`: one HTML file that works offline (no network
/// request), with `title` in its heading and `panel` in its side panel.
///
/// # Errors
/// [`Error::NoSamples`], [`Error::Length`], [`Error::Waypoints`],
/// [`Error::Tolerance`] and [`Error::NonFinite`] for a run that does not
/// hold together; [`Error::Json`] if its data cannot be written.
pub fn page(title: &str, panel: &[PanelRow], run: &Run<'_>) -> Result<String> {
    let data = data::Data::of(title, panel, run)?;
    // `<` is escaped inside the JSON (only its strings can hold one), so no
    // `</script>` in a name can end the data block early.
    let json = serde_json::to_string(&data)?.replace('<', "\\u003c");
    // The template is cut at its markers, so that a marker inside the
    // title or the data is never filled in.
    let mut page = String::with_capacity(TEMPLATE.len() + json.len() + SCRIPT.len());
    let mut rest = TEMPLATE;
    let title = escape_html(title);
    for (marker, text) in [
        ("@TITLE@", title.as_str()),
        ("@DATA@", json.as_str()),
        ("@SCRIPT@", SCRIPT),
    ] {
        let (before, after) = rest.split_once(marker).unwrap_or((rest, ""));
        page.push_str(before);
        page.push_str(text);
        rest = after;
    }
    page.push_str(rest);
    Ok(page)
}

/// Where a configuration's pool and path come from, for the page's title
/// and panel.
#[derive(Debug, Clone, Copy)]
pub struct Sources<'a> {
    /// The catalog: its file, or `built-in simple robot`.
    pub catalog: &'a str,
    /// The path: its file, or the named curve and its sampling.
    pub path: &'a str,
}

/// The page of `configuration` following the evaluator's path: its numbers
/// are those of a ranking with the same settings
/// ([`Evaluator::evaluate`], then [`Evaluator::verify`]), and the run drawn
/// is the exact tracker's ([`Evaluator::follow`] with [`Method::Track`]),
/// the one the verified numbers describe.
///
/// # Errors
/// [`Error::Search`] when the configuration cannot be evaluated, and those
/// of [`page`].
///
/// # Panics
/// If the configuration was not built for the evaluator's catalog.
#[track_caller]
pub fn configuration_page(
    evaluator: &Evaluator<'_>,
    configuration: &Configuration,
    sources: Sources<'_>,
) -> Result<String> {
    let evaluation = evaluator.verify(evaluator.evaluate(configuration)?)?;
    let followed = evaluator.follow(configuration, Some(Method::Track))?;
    let settings = evaluator.settings();
    let title = format!(
        "{} of {} on {}",
        evaluation.label,
        evaluator.catalog().name(),
        sources.path
    );
    let panel = configuration_panel(&evaluation, sources, settings);
    let waypoints = modular_waypoints(&followed.robot);
    let trajectory = &followed.run.trajectory;
    let joint_values: Vec<f64> = (0..trajectory.sample_count())
        .flat_map(|k| trajectory.sample(k).iter().copied())
        .collect();
    let run = Run {
        chain: &followed.placed.chain,
        waypoints: &waypoints,
        targets: &followed.placed.targets,
        joint_values: &joint_values,
        achieved: &followed.run.generated,
        errors_m: &followed.run.error.per_sample_m,
        tolerance_m: settings.reach_tol_m,
        times: None,
    };
    page(&title, &panel, &run)
}

/// The side panel of a configuration: where it comes from, the settings,
/// and the screen's and the tracker's numbers.
fn configuration_panel(
    evaluation: &Evaluation,
    sources: Sources<'_>,
    settings: &modik_search::EvaluationSettings,
) -> Vec<PanelRow> {
    let mut rows = vec![
        PanelRow::new("configuration", &evaluation.label),
        PanelRow::new("catalog", sources.catalog),
        PanelRow::new("path", sources.path),
        PanelRow::new("placement", settings.placement.name()),
        PanelRow::new(
            "modules, joints",
            format!("{}, {}", evaluation.modules, evaluation.dof),
        ),
        PanelRow::heading(format!("screened by {}", evaluation.method.name())),
    ];
    metric_rows(&mut rows, &evaluation.screen);
    if let Some(verified) = &evaluation.verified {
        rows.push(PanelRow::heading("verified by the tracker"));
        metric_rows(&mut rows, verified);
    }
    rows.push(PanelRow::new("drawn", "the tracker's run"));
    rows
}

fn metric_rows(rows: &mut Vec<PanelRow>, m: &Metrics) {
    rows.extend([
        PanelRow::new("cost", number(m.cost)),
        PanelRow::new("actuation term", number(m.cost_terms.actuation)),
        PanelRow::new("inertia term", number(m.cost_terms.inertia)),
        PanelRow::new("error term", number(m.cost_terms.error)),
        PanelRow::new("mean error", format!("{} m", number(m.mean_error_m))),
        PanelRow::new("max error", format!("{} m", number(m.max_error_m))),
        PanelRow::new("followed", format!("{:.1} %", 100.0 * m.fraction_followed)),
        PanelRow::new("reaches the path", if m.reachable { "yes" } else { "no" }),
        PanelRow::new("limit steps", m.limit_steps.to_string()),
    ]);
}

/// Four decimals, in scientific notation away from 1.
fn number(value: f64) -> String {
    let plain = value == 0.0 || (1e-3..1e5).contains(&value.abs());
    if plain {
        format!("{value:.4}")
    } else {
        format!("{value:.3e}")
    }
}

/// `text` with `&`, `<`, `>` and `"` escaped for HTML.
fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests;
