//! Seeds over a chain's joint box, from which the first sample of a path is
//! solved globally when the start is not pinned (SPEC §6.1).

use modik_geometry::Chain;

/// How many points of the low-discrepancy sequence [`start_seeds`] takes.
pub const SEQUENCE_SEEDS: usize = 8;

/// The seeds of a free start, in the order they are tried:
///
/// 1. the middle of every range (0 for an unlimited slide, 0 for an
///    unlimited revolute joint), and for every revolute joint whose range
///    is wider than 2π that middle turned by ±2π where the range allows;
/// 2. [`SEQUENCE_SEEDS`] points of the additive recurrence
///    `u_{k,d} = frac(½ + k √p_d)`, `k = 1, 2, …` (`p_d` the d-th prime, a
///    Kronecker sequence), mapped onto each range (an unlimited revolute
///    joint onto `[−π, π)`, an unlimited slide kept at 0);
/// 3. every joint in turn at the lower and at the upper end of its range,
///    the others at the middle.
///
/// Within steps 1 and 3 the joints come in the order of their dimensions.
///
/// Joint `j` takes the sequence's dimension `dimensions[j]`: giving a joint
/// the same dimension wherever it stands in a chain (its module's place in
/// the catalog, say) makes the seeds of two chains that differ by the order
/// of their joints the same points, permuted. Deterministic: the same chain
/// always gets the same seeds.
///
/// # Panics
/// If `dimensions` has fewer entries than the chain has joints.
#[track_caller]
pub fn start_seeds(chain: &Chain, dimensions: &[usize]) -> Vec<Vec<f64>> {
    let joints = chain.joints();
    assert!(
        dimensions.len() >= joints.len(),
        "one sequence dimension per joint"
    );
    let boxes: Vec<Option<(f64, f64)>> = joints
        .iter()
        .map(|joint| match joint.limits {
            Some(l) => Some((l.lower, l.upper)),
            // One turn holds every placement of a joint whose motion repeats.
            None => joint.kind.period().map(|turn| (-0.5 * turn, 0.5 * turn)),
        })
        .collect();
    let middle: Vec<f64> = joints
        .iter()
        .map(|joint| joint.limits.map_or(0.0, |l| l.lower + 0.5 * l.span()))
        .collect();
    // Joints by their dimension, so that the seeds of permuted joints come
    // in the same order.
    let mut by_dimension: Vec<usize> = (0..joints.len()).collect();
    by_dimension.sort_by_key(|&j| dimensions[j]);
    let mut seeds = vec![middle.clone()];
    for &j in &by_dimension {
        let joint = &joints[j];
        let Some((l, full_turn)) = joint
            .limits
            .zip(joint.kind.period())
            .filter(|(l, full_turn)| l.span() > *full_turn)
        else {
            continue;
        };
        for turn in [-full_turn, full_turn] {
            let value = middle[j] + turn;
            if l.contains(value) {
                let mut seed = middle.clone();
                seed[j] = value;
                seeds.push(seed);
            }
        }
    }
    for k in 1..=SEQUENCE_SEEDS {
        seeds.push(
            boxes
                .iter()
                .zip(dimensions)
                .map(|(range, &d)| {
                    range.map_or(0.0, |(lower, upper)| {
                        let u = (0.5 + k as f64 * prime(d).sqrt()).fract();
                        lower + u * (upper - lower)
                    })
                })
                .collect(),
        );
    }
    for &j in &by_dimension {
        if let Some(l) = joints[j].limits {
            for end in [l.lower, l.upper] {
                let mut seed = middle.clone();
                seed[j] = end;
                seeds.push(seed);
            }
        }
    }
    seeds
}

/// The first primes, one per dimension of the sequence.
const PRIMES: [u16; 64] = [
    2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97,
    101, 103, 107, 109, 113, 127, 131, 137, 139, 149, 151, 157, 163, 167, 173, 179, 181, 191, 193,
    197, 199, 211, 223, 227, 229, 233, 239, 241, 251, 257, 263, 269, 271, 277, 281, 283, 293, 307,
    311,
];

/// The prime of dimension `d` (`prime(0)` = 2); dimensions past the table
/// reuse it from the start (they are two per module of a catalog, so only
/// catalogs of more than 32 modules do).
fn prime(d: usize) -> f64 {
    f64::from(PRIMES[d % PRIMES.len()])
}

#[cfg(test)]
mod tests {
    use super::*;
    use modik_geometry::{Joint, JointKind, JointLimits, Pose};
    use nalgebra::Vector3;

    #[test]
    fn primes_in_order() {
        let first: Vec<f64> = (0..8).map(prime).collect();
        assert_eq!(first, [2.0, 3.0, 5.0, 7.0, 11.0, 13.0, 17.0, 19.0]);
    }

    #[test]
    fn seeds_lie_in_the_ranges_and_permute_with_their_joints() {
        let joint = |kind, lower: f64, upper: f64| Joint {
            name: String::new(),
            kind,
            axis: Vector3::z_axis(),
            parent_from_joint: Pose::identity(),
            limits: Some(JointLimits { lower, upper }),
        };
        let a = joint(JointKind::Revolute, -4.0, 4.0);
        let b = joint(JointKind::Prismatic, 0.0, 0.5);
        let chain =
            Chain::new(vec![a.clone(), b.clone()], Pose::identity()).expect("two valid joints");
        let swapped = Chain::new(vec![b, a], Pose::identity()).expect("two valid joints");
        let seeds = start_seeds(&chain, &[3, 5]);
        let seeds_swapped = start_seeds(&swapped, &[5, 3]);
        assert_eq!(seeds[0], [0.0, 0.25]);
        for seed in &seeds {
            assert!(chain.within_limits(seed), "{seed:?}");
        }
        // The sequence's points are the same, the joints swapped.
        for (s, t) in seeds[1..=SEQUENCE_SEEDS].iter().zip(&seeds_swapped[1..]) {
            assert_eq!([s[0], s[1]], [t[1], t[0]]);
        }
        // Middle, 8 sequence points, 2 ends per joint (the revolute range
        // is 8 rad wide, but ±2π leaves it).
        assert_eq!(seeds.len(), 1 + SEQUENCE_SEEDS + 4);
    }
}
