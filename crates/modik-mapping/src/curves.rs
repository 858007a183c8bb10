//! The paper's curves by name, as the command line and the Python bindings
//! offer them.

use modik_path::nalgebra::Point3;
use modik_path::{Circle, Curve, CurvedSinusoid, Interval, PlanarSinusoid, Sampling};

use crate::arm::paper_arm_task_curve;

/// A built-in curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NamedCurve {
    /// `(cos t, sin t, sin 15t)`, π/3 ≤ t ≤ 2π/3. Paper: Eq. (53).
    CurvedSinusoid,
    /// The unit circle `(cos t, sin t, 0)`, 0 ≤ t < 2π. Paper: Eq. (49).
    Circle,
    /// The planar sinusoid `z = 0.01 sin(2π x / 0.5)` in the x–z plane from
    /// the origin over 1 m of x. Paper: Eqs. (51)–(52).
    PlanarSinusoid,
    /// The arm's task path `(0.6, −0.25, 0.3) + 0.25 (cos t, sin t, sin 15t)`
    /// m (SPEC §6, [`paper_arm_task_curve`]).
    ArmSinusoid,
}

impl NamedCurve {
    /// Every built-in curve.
    pub const ALL: [NamedCurve; 4] = [
        NamedCurve::CurvedSinusoid,
        NamedCurve::Circle,
        NamedCurve::PlanarSinusoid,
        NamedCurve::ArmSinusoid,
    ];

    /// The curve's name: `curved-sinusoid`, `circle`, `planar-sinusoid`,
    /// `arm-sinusoid`.
    pub fn name(self) -> &'static str {
        match self {
            NamedCurve::CurvedSinusoid => "curved-sinusoid",
            NamedCurve::Circle => "circle",
            NamedCurve::PlanarSinusoid => "planar-sinusoid",
            NamedCurve::ArmSinusoid => "arm-sinusoid",
        }
    }

    /// The curve.
    pub fn curve(self) -> Box<dyn Curve> {
        match self {
            NamedCurve::CurvedSinusoid => Box::new(CurvedSinusoid::paper()),
            NamedCurve::Circle => Box::new(Circle::paper()),
            NamedCurve::PlanarSinusoid => Box::new(PlanarSinusoid::paper(
                Point3::origin(),
                Interval::new(0.0, 1.0),
            )),
            NamedCurve::ArmSinusoid => Box::new(paper_arm_task_curve()),
        }
    }

    /// The sampling used when none is given: dt = 0.001 for the sinusoids
    /// in t, dt = 0.1 for the circle, 100 points for the planar sinusoid.
    pub fn default_sampling(self) -> Sampling {
        match self {
            NamedCurve::CurvedSinusoid | NamedCurve::ArmSinusoid => Sampling::Step { dt: 0.001 },
            NamedCurve::Circle => Sampling::Step { dt: 0.1 },
            NamedCurve::PlanarSinusoid => Sampling::Count { n: 100 },
        }
    }

    /// A short description of the curve sampled by `sampling`, e.g.
    /// `curved-sinusoid at dt = 0.01`.
    pub fn describe(self, sampling: &Sampling) -> String {
        match sampling {
            Sampling::Step { dt } => format!("{} at dt = {dt}", self.name()),
            Sampling::Count { n } => format!("{} with {n} points", self.name()),
        }
    }
}

modik_geometry::impl_names!(NamedCurve, "curve");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_reads_back() {
        for curve in NamedCurve::ALL {
            assert_eq!(curve.name().parse::<NamedCurve>(), Ok(curve));
        }
        let error = "helix".parse::<NamedCurve>().expect_err("not a curve");
        assert_eq!(
            error.to_string(),
            "unknown curve 'helix' (expected curved-sinusoid, circle, planar-sinusoid or arm-sinusoid)"
        );
    }
}
