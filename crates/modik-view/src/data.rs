//! The page's data: the run at the samples the page draws, as the script
//! reads it (JSON inside the page).

use modik_geometry::{Chain, Pose};
use nalgebra::Point3;
use serde::Serialize;

use crate::{Error, PanelRow, Result, Run};

/// The most samples a page draws. A longer run is drawn at this many
/// samples spread evenly over it (the first and the last included), so
/// that a page of any length opens at once and
/// stays a few megabytes; the off-path colouring still counts every
/// sample, and the panel says how many are drawn.
pub const MAX_DRAWN_SAMPLES: usize = 2000;

/// A joint as the panel and the renderer need it.
#[derive(Debug, Serialize)]
struct JointInfo<'a> {
    name: &'a str,
    /// `revolute` or `prismatic`.
    kind: &'static str,
    /// `rad` or `m`.
    unit: &'static str,
    /// `[lower, upper]`, when limited.
    limits: Option<[f64; 2]>,
}

/// Everything the script reads. Per drawn sample `j` (of `drawn.len()`):
/// `path[3j..3j+3]`, `tool[3j..]`, `error_m[j]`, `off[j]`, `q[dof·j..]`,
/// `points[3·skeleton·j..]`, `origins[3·dof·j..]` and `axes[3·dof·j..]`.
/// Positions are `f32`, plenty for drawing (the exact errors and joint
/// values are `f64`).
#[derive(Debug, Serialize)]
pub struct Data<'a> {
    title: &'a str,
    panel: &'a [PanelRow],
    joints: Vec<JointInfo<'a>>,
    /// Samples of the whole run.
    samples: usize,
    /// The indices of the samples drawn.
    drawn: Vec<usize>,
    /// The off-path tolerance, m.
    tolerance_m: f64,
    /// Samples of the whole run off the path.
    off_path: usize,
    /// The first of them.
    first_off_path: Option<usize>,
    path: Vec<f32>,
    tool: Vec<f32>,
    error_m: Vec<f64>,
    /// Whether any sample after the previous drawn one, up to this one, is
    /// off the path.
    off: Vec<bool>,
    q: Vec<f64>,
    times: Option<Vec<f64>>,
    /// Points of the chain's skeleton per drawn sample: the base, each
    /// link's waypoints, each joint's origin before and after its motion,
    /// the tool.
    skeleton: usize,
    points: Vec<f32>,
    /// Each joint's origin after its motion, base frame.
    origins: Vec<f32>,
    /// Each joint's unit axis, base frame.
    axes: Vec<f32>,
}

impl<'a> Data<'a> {
    /// The data of `run`, drawn at most at [`MAX_DRAWN_SAMPLES`] samples.
    pub fn of(title: &'a str, panel: &'a [PanelRow], run: &Run<'a>) -> Result<Self> {
        let n = check(run)?;
        let chain = run.chain;
        let dof = chain.dof();
        // Evenly spread, the first and the last included.
        let count = n.min(MAX_DRAWN_SAMPLES);
        let drawn: Vec<usize> = match count {
            1 => vec![0],
            _ => (0..count).map(|j| j * (n - 1) / (count - 1)).collect(),
        };
        let is_off = |k: usize| run.errors_m[k] > run.tolerance_m;
        let off_path = (0..n).filter(|&k| is_off(k)).count();
        let mut data = Self {
            title,
            panel,
            joints: joints(chain),
            samples: n,
            tolerance_m: run.tolerance_m,
            off_path,
            first_off_path: (0..n).find(|&k| is_off(k)),
            path: Vec::with_capacity(3 * drawn.len()),
            tool: Vec::with_capacity(3 * drawn.len()),
            error_m: Vec::with_capacity(drawn.len()),
            off: Vec::with_capacity(drawn.len()),
            q: Vec::with_capacity(dof * drawn.len()),
            times: run.times.map(|t| drawn.iter().map(|&k| t[k]).collect()),
            skeleton: 0,
            points: Vec::new(),
            origins: Vec::with_capacity(3 * dof * drawn.len()),
            axes: Vec::with_capacity(3 * dof * drawn.len()),
            drawn: Vec::new(),
        };
        let mut previous: Option<usize> = None;
        for &k in &drawn {
            let window = previous.map_or(k, |p| p + 1)..=k;
            data.off.push(window.into_iter().any(is_off));
            previous = Some(k);
            push_point(&mut data.path, &run.targets[k]);
            push_point(&mut data.tool, &run.achieved[k]);
            data.error_m.push(run.errors_m[k]);
            let q = &run.joint_values[dof * k..dof * (k + 1)];
            data.q.extend_from_slice(q);
            let before = data.points.len();
            data.skeleton_at(chain, run.waypoints, q);
            data.skeleton = (data.points.len() - before) / 3;
        }
        data.drawn = drawn;
        Ok(data)
    }

    /// Appends the skeleton, origins and axes of `chain` at `q`.
    fn skeleton_at(&mut self, chain: &Chain, waypoints: &[Vec<Pose>], q: &[f64]) {
        let none = Vec::new();
        let waypoints_of = |i: usize| waypoints.get(i).unwrap_or(&none);
        let mut previous = Pose::identity();
        push_point(&mut self.points, &Point3::origin());
        let tool = chain.for_each_frame(q, |i, frame| {
            for waypoint in waypoints_of(i) {
                push_pose(&mut self.points, &(previous * waypoint));
            }
            push_pose(
                &mut self.points,
                &(previous * chain.joints()[i].parent_from_joint),
            );
            push_pose(&mut self.points, frame);
            push_pose(&mut self.origins, frame);
            let axis = chain.world_axis(i, frame);
            push_point(&mut self.axes, &Point3::from(axis));
            previous = *frame;
        });
        for waypoint in waypoints_of(chain.dof()) {
            push_pose(&mut self.points, &(previous * waypoint));
        }
        push_pose(&mut self.points, &tool);
    }
}

/// The number of samples, once every series is checked against it.
fn check(run: &Run<'_>) -> Result<usize> {
    let n = run.targets.len();
    if n == 0 {
        return Err(Error::NoSamples);
    }
    let dof = run.chain.dof();
    let lengths = [
        ("tool positions", run.achieved.len()),
        ("errors", run.errors_m.len()),
        ("time stamps", run.times.map_or(n, <[f64]>::len)),
    ];
    for (what, found) in lengths {
        if found != n {
            return Err(Error::Length {
                what,
                expected: n,
                found,
            });
        }
    }
    if run.joint_values.len() != dof * n {
        return Err(Error::Length {
            what: "joint rows",
            expected: n,
            found: run.joint_values.len().checked_div(dof).unwrap_or(0),
        });
    }
    if !(run.waypoints.is_empty() || run.waypoints.len() == dof + 1) {
        return Err(Error::Waypoints {
            dof,
            found: run.waypoints.len(),
        });
    }
    if !(run.tolerance_m.is_finite() && run.tolerance_m >= 0.0) {
        return Err(Error::Tolerance {
            value: run.tolerance_m,
        });
    }
    let points = [("target", run.targets), ("tool position", run.achieved)];
    for (what, series) in points {
        for (sample, p) in series.iter().enumerate() {
            if let Some(&value) = p.iter().find(|v| !v.is_finite()) {
                return Err(Error::NonFinite {
                    what,
                    sample,
                    value,
                });
            }
        }
    }
    let scalars = [
        ("error", run.errors_m, 1),
        ("joint value", run.joint_values, dof.max(1)),
    ];
    for (what, series, per_sample) in scalars {
        if let Some((i, &value)) = series.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::NonFinite {
                what,
                sample: i / per_sample,
                value,
            });
        }
    }
    Ok(n)
}

fn joints(chain: &Chain) -> Vec<JointInfo<'_>> {
    chain
        .joints()
        .iter()
        .map(|joint| JointInfo {
            name: &joint.name,
            kind: joint.kind.name(),
            unit: joint.kind.unit(),
            limits: joint.limits.map(|l| [l.lower, l.upper]),
        })
        .collect()
}

/// Appends a point's coordinates as `f32`: drawing needs no more.
fn push_point(out: &mut Vec<f32>, p: &Point3<f64>) {
    out.extend(p.iter().map(|&v| v as f32));
}

fn push_pose(out: &mut Vec<f32>, pose: &Pose) {
    push_point(out, &Point3::from(pose.translation.vector));
}
