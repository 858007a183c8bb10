//! The one axis type of the crate: a unit vector, remembered as a signed
//! coordinate axis when it is one. Chain joints and the subproblems both use
//! it; a coordinate axis skips products with components that are exact
//! zeros, so both forms give the same values (to the sign of a zero).

use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};

/// The unit vector along `v`, or `None` when `v` has no direction (zero
/// or not finite). The vector is scaled by its largest component before it
/// is normalised, so no magnitude a finite `f64` can hold overflows or
/// underflows (`[1e200, 0, 0]` is the x axis, not a zero vector), and a
/// vector that is already unit to rounding is kept as it is (so a saved
/// axis reads back bit for bit).
pub fn unit_axis(v: &Vector3<f64>) -> Option<Unit<Vector3<f64>>> {
    let largest = v.amax();
    if !(largest.is_finite() && largest > 0.0) {
        return None;
    }
    if (v.norm() - 1.0).abs() <= 4.0 * f64::EPSILON {
        return Some(Unit::new_unchecked(*v));
    }
    Some(Unit::new_normalize(v / largest))
}

/// A unit axis through the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Axis {
    /// `sign · e_index`.
    Coordinate { index: usize, sign: f64 },
    /// Any other unit vector.
    General(Vector3<f64>),
}

impl Axis {
    /// The axis of a unit vector: a coordinate axis when it is exactly one.
    pub(crate) fn of(axis: &Unit<Vector3<f64>>) -> Self {
        let v = axis.into_inner();
        (0..3)
            .find_map(|index| {
                let sign = v[index];
                let others_zero = (0..3).all(|k| k == index || v[k] == 0.0);
                (others_zero && sign.abs() == 1.0).then_some(Self::Coordinate { index, sign })
            })
            .unwrap_or(Self::General(v))
    }

    /// The unit vector.
    #[inline]
    pub(crate) fn unit(self) -> Vector3<f64> {
        match self {
            Self::Coordinate { index, sign } => match index {
                0 => Vector3::new(sign, 0.0, 0.0),
                1 => Vector3::new(0.0, sign, 0.0),
                _ => Vector3::new(0.0, 0.0, sign),
            },
            Self::General(a) => a,
        }
    }

    /// `⟨a, v⟩`.
    #[inline]
    pub(crate) fn dot(self, v: &Vector3<f64>) -> f64 {
        match self {
            Self::Coordinate { index, sign } => {
                sign * match index {
                    0 => v.x,
                    1 => v.y,
                    _ => v.z,
                }
            }
            Self::General(a) => a.dot(v),
        }
    }

    /// `v − a⟨a, v⟩`, the part of `v` normal to the axis.
    #[inline]
    pub(crate) fn reject(self, v: &Vector3<f64>) -> Vector3<f64> {
        match self {
            Self::Coordinate { index, .. } => match index {
                0 => Vector3::new(0.0, v.y, v.z),
                1 => Vector3::new(v.x, 0.0, v.z),
                _ => Vector3::new(v.x, v.y, 0.0),
            },
            Self::General(a) => v - a * a.dot(v),
        }
    }

    /// `⟨a, u × v⟩`.
    #[inline]
    pub(crate) fn triple(self, u: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
        match self {
            Self::Coordinate { index, sign } => {
                sign * match index {
                    0 => u.y * v.z - u.z * v.y,
                    1 => u.z * v.x - u.x * v.z,
                    _ => u.x * v.y - u.y * v.x,
                }
            }
            Self::General(a) => a.dot(&u.cross(v)),
        }
    }

    /// `rotation · a`: for a coordinate axis, a column of the rotation
    /// matrix of the unit quaternion.
    #[inline]
    pub(crate) fn rotated(self, rotation: &UnitQuaternion<f64>) -> Vector3<f64> {
        match self {
            Self::Coordinate { index, sign } => {
                let (w, x, y, z) = (rotation.w, rotation.i, rotation.j, rotation.k);
                let column = match index {
                    0 => Vector3::new(
                        1.0 - 2.0 * (y * y + z * z),
                        2.0 * (x * y + w * z),
                        2.0 * (x * z - w * y),
                    ),
                    1 => Vector3::new(
                        2.0 * (x * y - w * z),
                        1.0 - 2.0 * (x * x + z * z),
                        2.0 * (y * z + w * x),
                    ),
                    _ => Vector3::new(
                        2.0 * (x * z + w * y),
                        2.0 * (y * z - w * x),
                        1.0 - 2.0 * (x * x + y * y),
                    ),
                };
                column * sign
            }
            Self::General(a) => rotation * a,
        }
    }

    /// `rotation ← rotation · R(a, angle)`, with `R(a, θ)` the unit
    /// quaternion `(cos θ/2, sin θ/2 · a)`.
    #[inline]
    pub(crate) fn turn(self, rotation: &mut UnitQuaternion<f64>, angle: f64) {
        let (s, c) = (0.5 * angle).sin_cos();
        let turn = match self {
            // (w, v) · (c, s e_k): the product with the zero components left out.
            Self::Coordinate { index, sign } => {
                let s = s * sign;
                let (w, x, y, z) = (rotation.w, rotation.i, rotation.j, rotation.k);
                let (w, x, y, z) = match index {
                    0 => (w * c - x * s, c * x + w * s, c * y + z * s, c * z - y * s),
                    1 => (w * c - y * s, c * x - z * s, c * y + w * s, c * z + x * s),
                    _ => (w * c - z * s, c * x + y * s, c * y - x * s, c * z + w * s),
                };
                Quaternion::new(w, x, y, z)
            }
            Self::General(a) => rotation.quaternion() * Quaternion::from_parts(c, a * s),
        };
        *rotation = UnitQuaternion::new_unchecked(turn);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use modik_testkit::{SeededRng, tol};

    /// docs/bad-input.md, huge but finite axes: huge and tiny finite vectors have directions; zero and
    /// non-finite ones have none.
    #[test]
    fn unit_axis_scales_before_normalising() {
        let x = unit_axis(&Vector3::new(1e200, 0.0, 0.0)).map(|u| u.into_inner());
        assert_eq!(x, Some(Vector3::x()));
        let tiny = unit_axis(&Vector3::new(0.0, 3e-320, 4e-320)).map(|u| u.into_inner());
        assert!(tiny.is_some_and(|t| (t - Vector3::new(0.0, 0.6, 0.8)).norm() <= tol::COMPOSE));
        assert_eq!(unit_axis(&Vector3::zeros()), None);
        assert_eq!(unit_axis(&Vector3::new(f64::INFINITY, 0.0, 0.0)), None);
        let saved = Vector3::new(0.6, 0.8, 0.0);
        assert_eq!(unit_axis(&saved).map(|u| u.into_inner()), Some(saved));
    }

    /// Every signed coordinate axis gives the general form's values: the
    /// products it skips are exact zeros.
    #[test]
    fn coordinate_axes_give_the_general_values() {
        let mut rng = SeededRng::new(2);
        for index in 0..3 {
            for sign in [1.0, -1.0] {
                let mut e = Vector3::zeros();
                e[index] = sign;
                let coordinate = Axis::of(&Unit::new_unchecked(e));
                assert_eq!(coordinate, Axis::Coordinate { index, sign });
                let general = Axis::General(e);
                for _ in 0..50 {
                    let (u, v) = (rng.vector(2.0), rng.vector(2.0));
                    let rotation = rng.pose().rotation;
                    assert_eq!(coordinate.dot(&u), general.dot(&u));
                    assert_eq!(coordinate.reject(&u), general.reject(&u));
                    assert!(
                        (coordinate.triple(&u, &v) - general.triple(&u, &v)).abs() <= tol::COMPOSE
                    );
                    let (a, b) = (coordinate.rotated(&rotation), general.rotated(&rotation));
                    assert!((a - b).norm() <= tol::COMPOSE);
                    let (mut a, mut b) = (rotation, rotation);
                    coordinate.turn(&mut a, u.x);
                    general.turn(&mut b, u.x);
                    assert!(a.angle_to(&b) <= tol::COMPOSE);
                    let reference =
                        rotation * UnitQuaternion::from_axis_angle(&Unit::new_unchecked(e), u.x);
                    assert!(a.angle_to(&reference) <= tol::COMPOSE);
                }
            }
        }
    }
}
