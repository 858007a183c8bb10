//! The fuzz targets: one checking function per entry point. Each panics
//! when its property fails (a panic inside the library is a finding too);
//! bolero's `#[test]`s and cargo-fuzz's targets call these and nothing
//! else.

use std::sync::OnceLock;

use bolero_generator::TypeGenerator;
use modik_geometry::{
    Chain, ChainBuilder, ChainDescription, ChainElement, Joint, JointKind, JointLimits, Pose,
    subproblem1, subproblem2, unit_axis,
};
use modik_mapping::{
    ClosestSettings, LimitPolicy, MappingSettings, Task, TrackingMode, chain_from_json,
    chain_from_toml, track_closest,
};
use modik_modular::{Catalog, Configuration, JointStart, ModularRobot, Placement};
use modik_path::{MapSettings, Path, Samples, map_path};
use modik_search::{
    PartDocument, RankingInputs, SearchSettings, Shard, SortKey, Verify, merge_parts, search_shard,
};
use modik_urdf::chain_from_urdf;
use nalgebra::{Isometry3, Matrix6xX, Translation3, UnitQuaternion, Vector3};

use crate::finite::first_non_finite;
use crate::input::{
    CatalogInput, ChainInput, ExportInput, MergeInput, Num, PartMutation, PointsInput, UrdfInput,
    vector,
};

/// Fields that may be `+inf` in an `Ok` result, as documented where they
/// are defined: a step's condition number is infinite at a singularity
/// (`modik_mapping::StepReport::condition_number`).
const MAY_BE_INFINITE: [&str; 1] = ["condition_number"];

/// Panics naming `what` if `value` holds a non-finite number.
#[track_caller]
fn assert_finite<T: std::fmt::Debug + ?Sized>(what: &str, value: &T) {
    if let Some(found) = first_non_finite(value, &MAY_BE_INFINITE) {
        panic!("{what} returned Ok with a non-finite number: {found}");
    }
}

/// The text of `data`, invalid UTF-8 replaced (the readers take `&str`).
fn text(data: &[u8]) -> std::borrow::Cow<'_, str> {
    String::from_utf8_lossy(data)
}

// ---------------------------------------------------------------------------
// Readers of text.
// ---------------------------------------------------------------------------

/// `text_readers`: the catalog reader (`Catalog::from_toml_str`,
/// `from_json_str`) and the arm reader (`chain_from_toml`,
/// `chain_from_json`) on the same arbitrary text. Property: no panic; an
/// `Ok` catalog or chain is finite, and a catalog written back
/// (`to_toml_string`) reads again.
pub fn text_readers(data: &[u8]) {
    let text = text(data);
    for catalog in [Catalog::from_toml_str(&text), Catalog::from_json_str(&text)]
        .into_iter()
        .flatten()
    {
        check_catalog(&catalog);
    }
    for chain in [chain_from_toml(&text), chain_from_json(&text)]
        .into_iter()
        .flatten()
    {
        assert_finite("the arm reader", &chain);
    }
}

fn check_catalog(catalog: &Catalog) {
    assert_finite("the catalog reader", catalog);
    let written = catalog.to_toml_string();
    if let Err(error) = Catalog::from_toml_str(&written) {
        panic!("a catalog written by to_toml_string does not read back: {error}\n{written}");
    }
}

/// `catalog_fields`: a generated catalog of at most 3 modules (any kind,
/// any numbers in every field) written as TOML and as JSON and read back
/// by `Catalog::from_toml_str` and `from_json_str`, so that the fuzzer
/// exercises validation past the parser. Property: as [`text_readers`].
pub fn catalog_fields(input: &CatalogInput) {
    let description = input.description();
    // The TOML and JSON writers refuse some descriptions (JSON has no NaN:
    // it writes `null`, which the reader then refuses); those are skipped.
    if let Ok(toml) = toml::to_string(&description)
        && let Ok(catalog) = Catalog::from_toml_str(&toml)
    {
        check_catalog(&catalog);
    }
    if let Ok(json) = serde_json::to_string(&description)
        && let Ok(catalog) = Catalog::from_json_str(&json)
    {
        check_catalog(&catalog);
    }
    if let Ok(catalog) = Catalog::from_description(description) {
        check_catalog(&catalog);
    }
}

/// `path_csv`: the path CSV reader (`Samples::read_csv`) on arbitrary
/// bytes, then `Path::from_samples` and the path-based map (`map_path`,
/// `MapSettings::fig4`). Property: no panic; every `Ok` is finite.
pub fn path_csv(data: &[u8]) {
    let Ok(samples) = Samples::read_csv(data) else {
        return;
    };
    assert_finite("Samples::read_csv", &samples);
    let Ok(path) = Path::from_samples(samples) else {
        return;
    };
    assert_finite("Path::from_samples", &path);
    if let Ok(map) = map_path(&path, &MapSettings::fig4()) {
        assert_finite("map_path", &map);
    }
}

// ---------------------------------------------------------------------------
// Geometry.
// ---------------------------------------------------------------------------

/// Input of [`subproblems`]: two axes and two points, any numbers.
#[derive(Debug, Clone, PartialEq, TypeGenerator)]
pub struct SubproblemInput {
    /// The first axis (normalised with `unit_axis`; skipped if it has none).
    pub axis1: [Num; 3],
    /// The second axis.
    pub axis2: [Num; 3],
    /// The point rotated.
    pub p: [Num; 3],
    /// The point to reach.
    pub q: [Num; 3],
}

/// `subproblems`: subproblem 1 about `axis1` from `p` to `q`, and
/// subproblem 2 about `axis1`, `axis2`. Property: no panic; an `Ok` angle,
/// solution pair or angle pair is finite.
pub fn subproblems(input: &SubproblemInput) {
    let (p, q) = (
        Vector3::from(vector(&input.p)),
        Vector3::from(vector(&input.q)),
    );
    let Some(a1) = unit_axis(&Vector3::from(vector(&input.axis1))) else {
        return;
    };
    if let Ok(angle) = subproblem1(&a1, &p, &q) {
        assert_finite("subproblem1", &angle);
    }
    let Some(a2) = unit_axis(&Vector3::from(vector(&input.axis2))) else {
        return;
    };
    if let Ok(solution) = subproblem2(&a1, &a2, &p, &q) {
        assert_finite("subproblem2", &solution);
        assert_finite("Subproblem2::solutions", &solution.solutions());
        assert_finite("Subproblem2::smallest", &solution.smallest());
    }
}

/// Sum of the magnitudes that forward kinematics adds up: every fixed
/// translation and every prismatic joint value (rotations are unit).
fn reach_sum(joints: &[Joint], tool: &Pose, q: &[f64]) -> f64 {
    let offsets: f64 = joints
        .iter()
        .map(|j| j.parent_from_joint.translation.vector.abs().sum())
        .sum();
    let slides: f64 = joints
        .iter()
        .zip(q)
        .map(|(j, &v)| j.kind.origin_displacement_m(v))
        .sum();
    offsets + slides + tool.translation.vector.abs().sum()
}

/// Forward kinematics, joint frames and the Jacobian of `chain` at `q`;
/// finite whenever every joint value is finite and the magnitudes they add
/// up stay far from overflow (below 1e300).
fn check_kinematics(chain: &Chain, q: &[f64]) {
    let fk = chain.forward_kinematics(q);
    let mut frames = vec![Pose::identity(); chain.dof()];
    let tool = chain.joint_frames_into(q, &mut frames);
    let jacobian: Matrix6xX<f64> = chain.jacobian(q);
    let _ = chain.within_limits(q);
    let bounded = q.iter().all(|v| v.is_finite())
        && reach_sum(chain.joints(), chain.last_from_tool(), q) < 1e300;
    if bounded {
        assert_finite("Chain::forward_kinematics", &fk);
        assert_finite("Chain::joint_frames_into", &(&frames, &tool));
        assert_finite("Chain::jacobian", &jacobian);
    }
}

/// `chain`: a generated arm (at most 8 elements, any numbers) through the
/// arm reader's validation (`Chain::try_from` its file form, and the file
/// written as TOML through `chain_from_toml`), and the same joints through
/// `Chain::new` directly (fixed transforms from any rotation vector, axes
/// normalised by nalgebra, limits as given). Property: no panic; an `Ok`
/// chain is finite, and so are its forward kinematics, joint frames and
/// Jacobian at finite joint values whose magnitudes add up to less than
/// 1e300.
pub fn chain(input: &ChainInput) {
    let description = input.description();
    if let Ok(toml) = toml::to_string(&description)
        && let Ok(chain) = chain_from_toml(&toml)
    {
        assert_finite("chain_from_toml", &chain);
        check_kinematics(&chain, &input.joint_values(chain.dof()));
    }
    if let Ok(chain) = Chain::try_from(description.clone()) {
        assert_finite("Chain::try_from(ChainDescription)", &chain);
        check_kinematics(&chain, &input.joint_values(chain.dof()));
    }
    let (joints, tool) = raw_joints(&description);
    if let Ok(chain) = Chain::new(joints, tool) {
        assert_finite("Chain::new", &chain);
        check_kinematics(&chain, &input.joint_values(chain.dof()));
    }
}

/// The description's joints without the reader's checks: fixed transforms
/// composed from nalgebra's own rotation (any angle), axes normalised by
/// nalgebra (NaN for a zero or overflowing axis, which `Chain::new` must
/// refuse).
fn raw_joints(description: &ChainDescription) -> (Vec<Joint>, Pose) {
    let mut builder = ChainBuilder::new();
    for element in &description.elements {
        let (name, kind, axis, limits) = match element {
            ChainElement::Fixed {
                translation_m,
                rotation_vector_rad,
            } => {
                builder.fixed(&Isometry3::from_parts(
                    Translation3::from(Vector3::from(*translation_m)),
                    UnitQuaternion::from_scaled_axis(Vector3::from(*rotation_vector_rad)),
                ));
                continue;
            }
            ChainElement::Revolute {
                name,
                axis,
                limits_rad,
            } => (name, JointKind::Revolute, axis, limits_rad),
            ChainElement::Prismatic {
                name,
                axis,
                limits_m,
            } => (name, JointKind::Prismatic, axis, limits_m),
        };
        builder.joint(
            name.clone(),
            kind,
            nalgebra::Unit::new_normalize(Vector3::from(*axis)),
            limits.map(|[lower, upper]| JointLimits { lower, upper }),
        );
    }
    builder.into_parts()
}

// ---------------------------------------------------------------------------
// Whole runs.
// ---------------------------------------------------------------------------

/// One worker thread for the search, built once: fuzzing runs one input at
/// a time, and the machine's cores belong to the fuzzer.
fn pool() -> &'static rayon::ThreadPool {
    static POOL: OnceLock<rayon::ThreadPool> = OnceLock::new();
    POOL.get_or_init(|| {
        match rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .thread_name(|_| "modik-fuzz-search".to_owned())
            .build()
        {
            Ok(pool) => pool,
            Err(error) => panic!("cannot start the search's thread: {error}"),
        }
    })
}

/// Input of [`search`].
#[derive(Debug, Clone, PartialEq, TypeGenerator)]
pub struct SearchInput {
    /// The pool (at most 3 modules).
    pub catalog: CatalogInput,
    /// The path (at most 6 points).
    pub path: PointsInput,
    /// `Absolute`, `PathAtTool`, `ToolAtPath` (`placement % 3`).
    pub placement: u8,
    /// Joints start at the lower end (`false`) or the middle of their ranges.
    pub start_middle: bool,
    /// Verify none, the best `n % 4`, or all (`verify % 6`: 0 none, 5 all).
    pub verify: u8,
    /// Sort by cost, max error or operations (`sort % 3`).
    pub sort: u8,
}

/// `search`: a whole `modik_search::search` on a generated pool of at most
/// 3 modules and a path of at most 6 points, with generated placement,
/// start, verification and sort key. Property: no panic; an `Ok` ranking is
/// finite (condition numbers may be `+inf`, as documented).
pub fn search(input: &SearchInput) {
    let Ok(catalog) = Catalog::from_description(input.catalog.description()) else {
        return;
    };
    let Ok(path) = Path::new(input.path.points()) else {
        return;
    };
    let mut settings = SearchSettings::for_catalog(&catalog);
    settings.evaluation.placement = match input.placement % 3 {
        0 => Placement::Absolute,
        1 => Placement::PathAtTool,
        _ => Placement::ToolAtPath,
    };
    if input.start_middle {
        settings.evaluation.start = JointStart::Middle;
    }
    decode_verify_and_sort(&mut settings, input.verify, input.sort);
    if let Ok(ranking) = pool().install(|| modik_search::search(&catalog, &path, &settings)) {
        assert_finite("modik_search::search", &ranking);
    }
}

/// Input of [`track`].
#[derive(Debug, Clone, PartialEq, TypeGenerator)]
pub struct TrackInput {
    /// The arm (at most 8 elements) and its start joint values.
    pub chain: ChainInput,
    /// The path (at most 6 points).
    pub path: PointsInput,
    /// Newton, closed loop or open loop (`mode % 3`).
    pub mode: u8,
    /// Enforce joint limits (`LimitPolicy::Reject`) or report them.
    pub reject_limits: bool,
}

/// `track`: `modik_mapping::track` of a generated arm (at most 8 elements)
/// through a path of at most 6 points from generated start values, in a
/// generated mode, and the exact tracker (`track_closest`) on the same
/// input. Property: no panic; an `Ok` trajectory is finite (condition
/// numbers may be `+inf`, as documented).
pub fn track(input: &TrackInput) {
    let Ok(chain) = Chain::try_from(input.chain.description()) else {
        return;
    };
    let Ok(path) = Path::new(input.path.points()) else {
        return;
    };
    let q_start = input.chain.joint_values(chain.dof());
    let mode = match input.mode % 3 {
        0 => TrackingMode::Newton,
        1 => TrackingMode::ClosedLoop,
        _ => TrackingMode::OpenLoop,
    };
    let limits = if input.reject_limits {
        LimitPolicy::Reject
    } else {
        LimitPolicy::Report
    };
    let settings = MappingSettings::reference()
        .with_mode(mode)
        .with_limits(limits);
    let task = Task::from_path(&path);
    if let Ok(trajectory) = modik_mapping::track(&chain, &task, &q_start, &settings) {
        assert_finite("modik_mapping::track", &trajectory);
        assert_finite("Trajectory::summary", &trajectory.summary());
    }
    if let Ok(closest) = track_closest(
        &chain,
        path.points(),
        &q_start,
        &ClosestSettings::reference(),
    ) {
        assert_finite("modik_mapping::track_closest", &closest);
    }
}

// ---------------------------------------------------------------------------
// URDF.
// ---------------------------------------------------------------------------

/// `urdf`: the URDF reader (`chain_from_urdf`) on arbitrary bytes as text,
/// and on the same bytes decoded as a generated robot ([`UrdfInput`]: up to
/// 8 links and joints between any two of them, so chains, branches,
/// cycles, two parents and missing links; any numbers and odd spellings
/// of them; nesting up to 255 levels; base and tip asked for or not).
/// Property: no panic (and no stack overflow); an `Ok` chain is finite,
/// and so are its kinematics ([`chain`]'s check) at the generated joint
/// values.
pub fn urdf(data: &[u8]) {
    let text = text(data);
    if let Ok(chain) = chain_from_urdf(&text, None, None) {
        assert_finite("chain_from_urdf", &chain);
        check_kinematics(&chain, &vec![0.0; chain.dof()]);
    }
    if let Some(input) = crate::input::from_bytes::<UrdfInput>(data) {
        urdf_generated(&input);
    }
}

/// [`urdf`] on a generated robot.
fn urdf_generated(input: &UrdfInput) {
    let text = input.text();
    let base = input.base.map(|b| input.link(b));
    let tip = input.tip.map(|t| input.link(t));
    if let Ok(chain) = chain_from_urdf(&text, base.as_deref(), tip.as_deref()) {
        assert_finite("chain_from_urdf", &chain);
        check_kinematics(&chain, &input.joint_values(chain.dof()));
    }
}

/// How far an exported chain read back may be from the configuration's:
/// forward kinematics' rotation entries within this, and its translation
/// within this times `1 + ` the lengths it adds up (m). URDF writes
/// decimal text, which Rust writes and reads exactly, and roll–pitch–yaw
/// angles, a few ulp off each; a chain of at most 3 modules composes at
/// most a dozen transforms, so a few hundred ulp. (The round trip's
/// property test in modik-urdf uses the same bound, `FK_ROUND_TRIP`.)
pub const EXPORT_ROUND_TRIP: f64 = 1e-12;

/// `export_roundtrip`: a generated pool of at most 3 modules labelled by
/// any label ([`ExportInput`]: the names an export writes for itself,
/// characters XML 1.0 cannot hold, any characters), and a configuration
/// of it, exported (`modik_urdf::export_string`) and read back
/// (`chain_from_urdf`). Property: for every pool the catalog reader
/// accepts, the export succeeds and reads back as the configuration's
/// chain: its joints in order, of the same kinds, named `urdf_name` of
/// modik's names, with the same limits (an unlimited slide reads back
/// limited to ±`PRISMATIC_UNLIMITED_M`) and axes (to the rounding of a
/// renormalisation), and forward kinematics within
/// [`EXPORT_ROUND_TRIP`] at the generated joint values.
pub fn export_roundtrip(input: &ExportInput) {
    let Ok(catalog) = Catalog::from_description(input.description()) else {
        return;
    };
    let Ok(configuration) = Configuration::new(&catalog, input.indices(catalog.len())) else {
        return;
    };
    let Ok(robot) = ModularRobot::new(&catalog, &configuration) else {
        return;
    };
    let text = match modik_urdf::export_string(&catalog, &configuration) {
        Ok(text) => text,
        Err(error) => panic!("export_string failed on a valid configuration: {error}"),
    };
    let read = match chain_from_urdf(&text, None, None) {
        Ok(chain) => chain,
        Err(error) => panic!("an export does not read back: {error}\n{text}"),
    };
    let original = robot.chain();
    let names =
        |chain: &Chain| -> Vec<String> { chain.joints().iter().map(|j| j.name.clone()).collect() };
    let expected: Vec<String> = names(original)
        .iter()
        .map(|n| modik_urdf::urdf_name(n).into_owned())
        .collect();
    assert_eq!(names(&read), expected, "joint names\n{text}");
    for (a, b) in read.joints().iter().zip(original.joints()) {
        assert_eq!(a.kind, b.kind, "joint {}", a.name);
        let limits = match b.limits {
            None if b.kind.translates() => Some(JointLimits {
                lower: -modik_urdf::PRISMATIC_UNLIMITED_M,
                upper: modik_urdf::PRISMATIC_UNLIMITED_M,
            }),
            limits => limits,
        };
        assert_eq!(a.limits, limits, "joint {}", a.name);
        let axis_gap = (a.axis.into_inner() - b.axis.into_inner()).amax();
        assert!(
            axis_gap <= 4.0 * f64::EPSILON,
            "joint {}: axis {axis_gap:e} off",
            a.name
        );
    }
    let q = input.joint_values(original.dof());
    let (ta, tb) = (read.forward_kinematics(&q), original.forward_kinematics(&q));
    let rotation_gap = (ta.rotation.to_rotation_matrix().matrix()
        - tb.rotation.to_rotation_matrix().matrix())
    .amax();
    let translation_gap = (ta.translation.vector - tb.translation.vector).amax();
    let reach = reach_sum(original.joints(), original.last_from_tool(), &q);
    assert!(
        rotation_gap <= EXPORT_ROUND_TRIP && translation_gap <= EXPORT_ROUND_TRIP * (1.0 + reach),
        "read back, the tool is {translation_gap:e} m and {rotation_gap:e} (rotation) off, at q = {q:?} (reach {reach:e} m)\n{text}"
    );
}

// ---------------------------------------------------------------------------
// Merging parts.
// ---------------------------------------------------------------------------

/// `merge`: the part-document reader (`PartDocument::from_json`) on
/// arbitrary bytes as text, each part read merged alone and with itself
/// (`merge_parts`); and the same bytes decoded as a [`MergeInput`]: the
/// honest parts of a split ranking (`search_shard` of a generated pool of
/// at most 3 modules on a path of at most 6 points, in 1–3 shards), as
/// JSON, changed by up to 4 mutations (a number, a whole number or a
/// string replaced, a result removed, a part repeated or left out), read
/// back and merged. Property: no panic, no hang, and an `Ok` merge is
/// finite. (What a merge refuses is the merge's own contract; this target
/// holds it to no more than not failing badly.)
pub fn merge(data: &[u8]) {
    let text = text(data);
    if let Ok(part) = PartDocument::from_json(&text) {
        let one = vec![("a".to_owned(), part.clone())];
        check_merge(one, None);
        check_merge(
            vec![("a".to_owned(), part.clone()), ("b".to_owned(), part)],
            None,
        );
    }
    if let Some(input) = crate::input::from_bytes::<MergeInput>(data) {
        merge_generated(&input);
    }
}

/// `merge_parts` on one worker thread; an `Ok` is finite.
fn check_merge(parts: Vec<(String, PartDocument)>, top: Option<usize>) {
    if let Ok(merged) = pool().install(|| merge_parts(parts, top)) {
        assert_finite("merge_parts", &merged.ranking);
    }
}

/// Sets `settings`' verification (`verify % 6`: 0 none, 1–4 the best 0–3,
/// 5 all) and sort key (`sort % 3`: cost, max error, operations) from
/// generated bytes.
fn decode_verify_and_sort(settings: &mut SearchSettings, verify: u8, sort: u8) {
    settings.verify = match verify % 6 {
        0 => Verify::None,
        5 => Verify::All,
        n => Verify::Best(usize::from(n - 1)),
    };
    settings.sort_by = match sort % 3 {
        0 => SortKey::Cost,
        1 => SortKey::MaxError,
        _ => SortKey::Operations,
    };
}

/// [`merge`] on generated parts.
fn merge_generated(input: &MergeInput) {
    let Ok(catalog) = Catalog::from_description(input.catalog.description()) else {
        return;
    };
    let Ok(path) = Path::new(input.path.points()) else {
        return;
    };
    let mut settings = SearchSettings::for_catalog(&catalog);
    decode_verify_and_sort(&mut settings, input.verify, input.sort);
    if let Some(top) = input.top {
        settings.top = usize::from(top % 4);
    }
    let count = u64::from(input.shards % 3 + 1);
    let inputs = RankingInputs {
        catalog: &catalog,
        catalog_source: "fuzzed",
        path: &path,
        path_source: "fuzzed",
        settings: &settings,
    };
    let mut parts: Vec<serde_json::Value> = Vec::new();
    for index in 0..count {
        let shard = Shard { index, count };
        let Ok(part) =
            pool().install(|| search_shard(&catalog, &path, &settings, shard, &mut |_| {}))
        else {
            return;
        };
        let Ok(json) = PartDocument::new(&inputs, part).to_json() else {
            return;
        };
        match serde_json::from_str(&json) {
            Ok(value) => parts.push(value),
            Err(error) => panic!("a part's own JSON does not parse: {error}"),
        }
    }
    for mutation in &input.mutations {
        mutate(&mut parts, mutation);
    }
    let read: Vec<(String, PartDocument)> = parts
        .iter()
        .enumerate()
        .filter_map(|(k, value)| {
            let part = PartDocument::from_json(&value.to_string()).ok()?;
            Some((format!("part {k}"), part))
        })
        .collect();
    check_merge(read, input.merge_top.map(usize::from));
}

/// Applies `mutation` to the parts' JSON.
fn mutate(parts: &mut Vec<serde_json::Value>, mutation: &PartMutation) {
    use serde_json::Value;
    let pick = |n: u8, len: usize| usize::from(n) % len.max(1);
    match *mutation {
        PartMutation::Number { at, value } => {
            let value =
                serde_json::Number::from_f64(value.value()).map_or(Value::Null, Value::Number);
            if let Some(slot) = nth_leaf(parts, usize::from(at), &|v| v.is_number()) {
                *slot = value;
            }
        }
        PartMutation::Integer { at, value } => {
            let value = match value % 6 {
                0 => Value::from(0),
                1 => Value::from(1),
                2 => Value::from(u32::MAX),
                3 => Value::from(i64::MAX),
                4 => Value::from(u64::MAX),
                _ => Value::from(-1),
            };
            if let Some(slot) = nth_leaf(parts, usize::from(at), &|v| v.is_number()) {
                *slot = value;
            }
        }
        PartMutation::Text { at, value } => {
            let value = match value % 3 {
                0 => "",
                1 => "x",
                _ => modik_search::RANKING_SCHEMA,
            };
            if let Some(slot) = nth_leaf(parts, usize::from(at), &|v| v.is_string()) {
                *slot = Value::from(value);
            }
        }
        PartMutation::DropResult { part, at } => {
            let len = parts.len();
            if let Some(results) = parts
                .get_mut(pick(part, len))
                .and_then(|p| p.pointer_mut("/part/results"))
                .and_then(Value::as_array_mut)
                && !results.is_empty()
            {
                let at = pick(at, results.len());
                results.remove(at);
            }
        }
        PartMutation::Repeat { part } => {
            if let Some(copy) = parts.get(pick(part, parts.len())).cloned() {
                parts.push(copy);
            }
        }
        PartMutation::Drop { part } => {
            if !parts.is_empty() {
                let at = pick(part, parts.len());
                parts.remove(at);
            }
        }
    }
}

/// The `n`-th leaf (depth first over every part, counted modulo the number
/// of leaves) that `is` accepts.
fn nth_leaf<'a>(
    parts: &'a mut [serde_json::Value],
    n: usize,
    is: &dyn Fn(&serde_json::Value) -> bool,
) -> Option<&'a mut serde_json::Value> {
    fn collect<'a>(
        value: &'a mut serde_json::Value,
        is: &dyn Fn(&serde_json::Value) -> bool,
        out: &mut Vec<&'a mut serde_json::Value>,
    ) {
        match value {
            serde_json::Value::Array(items) => {
                for item in items {
                    collect(item, is, out);
                }
            }
            serde_json::Value::Object(fields) => {
                for (_, item) in fields.iter_mut() {
                    collect(item, is, out);
                }
            }
            leaf => {
                if is(leaf) {
                    out.push(leaf);
                }
            }
        }
    }
    let mut leaves = Vec::new();
    for part in parts.iter_mut() {
        collect(part, is, &mut leaves);
    }
    if leaves.is_empty() {
        return None;
    }
    let at = n % leaves.len();
    leaves.into_iter().nth(at)
}
